// Writes a long CID-SIMS folder (many small frames, 200 Hz IMU) for checking that reading it
// keeps peak memory flat:  make_long_cid_sims DIR FRAMES [WIDTH HEIGHT]
//   /usr/bin/time -v pgdvio info --dataset DIR
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

namespace {

std::string stamp(double t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", t);
  return buf;
}

void write_calibration(const std::string& dir, int w, int h) {
  std::ofstream c(dir + "/calibration.yaml");
  c << "%YAML:1.0\ndepth_factor: 1000\ncam_width: " << w << "\ncam_height: " << h << "\n"
    << "cam_k: !!opencv-matrix\n  rows: 4\n  cols: 1\n  dt: d\n  data: [" << w * 0.6 << ", "
    << w * 0.6 << ", " << w / 2.0 << ", " << h / 2.0 << "]\n"
    << "T_ItoC: !!opencv-matrix\n  rows: 4\n  cols: 4\n  dt: d\n"
    << "  data: [1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1.]\n"
    << "timeshift_CtoI: 0.0\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 && argc != 5) {
    std::fprintf(stderr, "usage: %s DIR FRAMES [WIDTH HEIGHT]\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  const int frames = std::atoi(argv[2]);
  const int w = argc == 5 ? std::atoi(argv[3]) : 160;
  const int h = argc == 5 ? std::atoi(argv[4]) : 120;
  std::filesystem::create_directories(dir + "/color");
  std::filesystem::create_directories(dir + "/depth");
  write_calibration(dir, w, h);
  cv::RNG rng(1);
  cv::Mat color(h, w, CV_8UC3), depth(h, w, CV_16UC1);
  std::ofstream assoc(dir + "/associations.txt");
  for (int i = 0; i < frames; ++i) {
    const std::string t = stamp(1.0 + i / 30.0);
    rng.fill(color, cv::RNG::UNIFORM, 0, 256);
    rng.fill(depth, cv::RNG::UNIFORM, 300, 5000);
    cv::imwrite(dir + "/color/" + t + ".png", color);
    cv::imwrite(dir + "/depth/" + t + ".png", depth);
    assoc << t << " color/" << t << ".png " << t << " depth/" << t << ".png\n";
  }
  std::ofstream imu(dir + "/imu.txt");
  const long samples = static_cast<long>(frames / 30.0 * 200.0);
  for (long k = 0; k < samples; ++k) {
    imu << stamp(1.0 + k / 200.0) << " 0.01 -0.02 0.03 0.1 -9.81 0.2\n";
  }
  return 0;
}
