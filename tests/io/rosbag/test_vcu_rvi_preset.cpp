// The VCU-RVI preset (config/vcu_rvi.yaml) opening a bag in that dataset's layout end to end:
// open_dataset's kind detection and calibration, then the bag source with the preset's topics and
// acceleration scale.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "pgdvio/io/config.hpp"
#include "pgdvio/io/dataset.hpp"
#include "synthetic_bag.hpp"

namespace pgdvio {
namespace {

TEST(VcuRviPreset, ReadsAVcuRviLayoutBagInSiUnits) {
  const Config config = load_config(std::string(PGDVIO_SOURCE_DIR) + "/config/vcu_rvi.yaml");
  const auto bag = std::filesystem::temp_directory_path() /
                   ("pgdvio_vcu_rvi_" + std::to_string(::getpid()) + ".bag");
  testing::SyntheticBagSpec spec;  // the dataset's topics and encodings, at its 640x480
  spec.frames = 3;
  spec.width = 640;
  spec.height = 480;
  testing::write_synthetic_bag(bag.string(), spec);

  ASSERT_EQ(detect_dataset(bag.string()), DatasetKind::kBag);
  const std::unique_ptr<DatasetSource> source = open_dataset(bag.string(), config);
  EXPECT_EQ(source->calibration().camera.width, 640);
  EXPECT_EQ(source->calibration().camera.fx, 459.357);
  int frames = 0, imus = 0;
  while (auto event = source->next()) {
    if (const auto* imu = std::get_if<ImuSample>(&*event)) {
      // The IMU's -1 g along z (units of g, sign flipped) is +9.81 m/s² of specific force.
      EXPECT_EQ(imu->accel, -9.81 * testing::synthetic_accel_g(imus));
      EXPECT_EQ(imu->accel.z(), 9.81);
      ++imus;
    } else {
      const RgbdFrame& f = std::get<RgbdFrame>(*event);
      EXPECT_EQ(f.color.cols, 640);
      EXPECT_EQ(f.depth.at<float>(479, 639),
                static_cast<float>(testing::synthetic_depth_mm(frames, 639, 479) / 1000.0));
      ++frames;
    }
  }
  std::filesystem::remove(bag);
  EXPECT_EQ(frames, 3);
  EXPECT_EQ(imus, testing::synthetic_imu_count(spec));
}

}  // namespace
}  // namespace pgdvio
