// The bag source's interface used from C++20 (the rest of pgdvio), through DatasetSource.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "pgdvio/io/bag_source.hpp"
#include "synthetic_bag.hpp"

static_assert(__cplusplus >= 202002L, "this test checks that C++20 code can use the bag source");

namespace pgdvio {
namespace {

TEST(BagSourceCxx20, StreamsThroughTheDatasetSourceInterface) {
  const auto bag = std::filesystem::temp_directory_path() /
                   ("pgdvio_bag_cxx20_" + std::to_string(::getpid()) + ".bag");
  testing::SyntheticBagSpec spec;
  spec.frames = 5;
  testing::write_synthetic_bag(bag.string(), spec);
  BagOptions options;
  options.accel_scale = -9.81;
  const std::unique_ptr<DatasetSource> source = open_bag_source(bag.string(), options, {});
  int frames = 0, imus = 0;
  while (auto event = source->next()) {
    if (const auto* imu = std::get_if<ImuSample>(&*event)) {
      EXPECT_EQ(imu->accel, -9.81 * testing::synthetic_accel_g(imus));
      ++imus;
    } else {
      EXPECT_EQ(std::get<RgbdFrame>(*event).t, spec.t0 + frames * spec.frame_period);
      ++frames;
    }
  }
  std::filesystem::remove(bag);
  EXPECT_EQ(frames, 5);
  EXPECT_EQ(imus, testing::synthetic_imu_count(spec));
}

}  // namespace
}  // namespace pgdvio
