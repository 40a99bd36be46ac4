// Streams a bag through the bag source and prints what it delivered (see write_synthetic_bag_main.cpp).
#include <cstdio>
#include <variant>

#include "pgdvio/core/error.hpp"
#include "pgdvio/io/bag_source.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s BAG\n", argv[0]);
    return 2;
  }
  try {
    pgdvio::BagSource source(argv[1], pgdvio::BagOptions{}, pgdvio::SensorCalibration{});
    double depth_sum = 0.0;
    while (auto event = source.next()) {
      if (const auto* frame = std::get_if<pgdvio::RgbdFrame>(&*event))
        depth_sum += frame->depth.at<float>(frame->depth.rows / 2, frame->depth.cols / 2);
    }
    const pgdvio::BagStats& s = source.stats();
    std::printf("frames %ld imu %ld unpaired color %ld depth %ld centre depth sum %.3f m\n", s.frames,
                s.imu_samples, s.unpaired_color, s.unpaired_depth, depth_sum);
  } catch (const pgdvio::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  return 0;
}
