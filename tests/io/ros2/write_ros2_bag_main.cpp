// Writes a synthetic ROS 2 bag of a given length, to measure the ROS 2 readers' peak memory:
//   pgdvio_write_ros2_bag long.mcap 2000 640 480
//   /usr/bin/time -v pgdvio info --dataset long.mcap --config CFG   (compare "Maximum resident set size")
// CFG: sensors.camera of the size written and bag topics /cam0/color, /cam0/depth, /imu.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "ros2_bag_writer.hpp"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s OUT.db3|OUT.mcap FRAMES WIDTH HEIGHT\n", argv[0]);
    return 2;
  }
  pgdvio::testing::SyntheticRos2Spec spec;
  spec.frames = std::atoi(argv[2]);
  spec.width = std::atoi(argv[3]);
  spec.height = std::atoi(argv[4]);
  const std::string out = argv[1];
  try {
    const bool mcap = out.size() > 5 && out.substr(out.size() - 5) == ".mcap";
    auto w = mcap ? pgdvio::testing::make_mcap_writer(out, {"zstd", 1u << 20, true, true})
                  : pgdvio::testing::make_db3_writer(out);
    pgdvio::testing::write_synthetic_ros2(*w, spec);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
