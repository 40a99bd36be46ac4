// libFuzzer target: the ROS1 bag reader (structure check, librosbag, message decoding). The input
// is the bag file; it is read with the default topics and an 8x6 calibration, as the seed bags
// (tests/io/rosbag's synthetic writer) are, and drained.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_util.hpp"
#include "pgdvio/core/error.hpp"
#include "pgdvio/io/bag_source.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = pgdvio::fuzz::scratch("bag") / "input.bag";
  pgdvio::fuzz::write_bytes(file, std::string_view(reinterpret_cast<const char*>(data), size));
  pgdvio::SensorCalibration calib;
  calib.camera.width = 8;
  calib.camera.height = 6;
  calib.camera.fx = calib.camera.fy = 6.0;
  calib.camera.cx = 3.5;
  calib.camera.cy = 2.5;
  try {
    auto source = pgdvio::open_bag_source(file.string(), pgdvio::BagOptions{}, calib);
    pgdvio::fuzz::drain(*source);
  } catch (const pgdvio::InputError&) {
  }
  return 0;
}
