// open_dataset on a ROS1 bag in the VCU-RVI layout (written by the bag tests' writer): the
// preset's calibration and accel_scale reach the bag source; without a calibration it refuses.
#include <gtest/gtest.h>

#include "pgdvio/core/error.hpp"
#include "pgdvio/io/dataset.hpp"
#include "synthetic_bag.hpp"
#include "test_util.hpp"

namespace pgdvio {
namespace {

TEST(OpenDatasetBag, VcuRviPresetScalesAccelerationAndSuppliesCalibration) {
  const TempDir dir;
  const std::string bag = dir.path() + "/seq.bag";
  testing::SyntheticBagSpec spec;
  spec.frames = 3;
  testing::write_synthetic_bag(bag, spec);
  EXPECT_EQ(detect_dataset(bag), DatasetKind::kBag);

  Config cfg = load_config(std::string(PGDVIO_SOURCE_DIR) + "/config/vcu_rvi.yaml");
  cfg.sensors.camera.width = spec.width;  // the synthetic images are small
  cfg.sensors.camera.height = spec.height;
  auto src = open_dataset(bag, cfg);
  EXPECT_EQ(src->calibration().camera.fx, 459.357);
  long frames = 0;
  int j = 0;
  while (auto ev = src->next()) {
    if (std::holds_alternative<RgbdFrame>(*ev)) {
      ++frames;
      continue;
    }
    const ImuSample& s = std::get<ImuSample>(*ev);
    const Eigen::Vector3d expect = -9.81 * testing::synthetic_accel_g(j++);
    EXPECT_NEAR((s.accel - expect).norm(), 0.0, 1e-9) << j;
  }
  EXPECT_EQ(frames, 3);
  EXPECT_EQ(j, testing::synthetic_imu_count(spec));
}

TEST(OpenDatasetBag, CameraInfoTopicGivesTheIntrinsics) {
  const TempDir dir;
  const std::string bag = dir.path() + "/seq.bag";
  testing::SyntheticBagSpec spec;
  spec.frames = 3;
  spec.camera_info = true;
  testing::write_synthetic_bag(bag, spec);
  Config cfg;
  cfg.bag.camera_info_topic = "/cam0/camera_info";
  const SensorCalibration c = dataset_calibration(bag, cfg);
  EXPECT_EQ(c.camera.width, spec.width);
  EXPECT_EQ(c.camera.height, spec.height);
  EXPECT_EQ(c.camera.fx, 7.5);
  EXPECT_EQ(c.camera.fy, 7.25);
  EXPECT_EQ(c.camera.cx, 3.5);
  EXPECT_EQ(c.camera.cy, 2.5);
  EXPECT_EQ(c.camera.k1, 0.01);
  EXPECT_EQ(c.camera.k2, -0.002);
  auto src = open_dataset(bag, cfg);
  long frames = 0;
  while (auto ev = src->next()) frames += std::holds_alternative<RgbdFrame>(*ev);
  EXPECT_EQ(frames, 3);
  cfg.bag.camera_info_topic = "/cam0/color";
  try {
    dataset_calibration(bag, cfg);
    FAIL() << "an image topic was read as CameraInfo";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), bag + ": topic /cam0/color has type sensor_msgs/Image, expected "
                                           "sensor_msgs/CameraInfo");
  }
}

TEST(OpenDatasetBag, BagWithoutCalibrationIsAnError) {
  const TempDir dir;
  const std::string bag = dir.path() + "/seq.bag";
  testing::write_synthetic_bag(bag, testing::SyntheticBagSpec{});
  try {
    open_dataset(bag, Config{});
    FAIL() << "opened a bag with no calibration";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a bag carries no calibration"), std::string::npos);
  }
}

}  // namespace
}  // namespace pgdvio
