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
