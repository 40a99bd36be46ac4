#pragma once
// Writes small CID-SIMS and TUM folders with real PNGs for the reader tests.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <fstream>
#include <string>

#include "test_util.hpp"

namespace pgdvio::testing {

inline std::string stamp(double t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", t);
  return buf;
}

/// Colour image whose pixel (0,0) encodes the frame index; depth raw = 1000 + 10*index + column.
inline void write_images(const std::string& dir, const std::string& color_rel,
                         const std::string& depth_rel, int index, int w, int h) {
  cv::Mat color(h, w, CV_8UC3, cv::Scalar(10, 20, 30));
  color.at<cv::Vec3b>(0, 0) = cv::Vec3b(static_cast<uchar>(index), 1, 2);
  cv::Mat depth(h, w, CV_16UC1);
  for (int c = 0; c < w; ++c) depth.col(c).setTo(1000 + 10 * index + c);
  depth.at<uint16_t>(h - 1, w - 1) = 0;  // a missing measurement
  cv::imwrite(dir + "/" + color_rel, color);
  cv::imwrite(dir + "/" + depth_rel, depth);
}

inline const char* kCidCalibration =
    "%YAML:1.0\n"
    "gyroscope_noise_density: 0.0002\n"
    "gyroscope_random_walk: 3.0e-05\n"
    "accelerometer_noise_density: 0.002\n"
    "accelerometer_random_walk: 0.0003\n"
    "depth_factor: 1000\n"
    "cam_width: 8\n"
    "cam_height: 6\n"
    "cam_k: !!opencv-matrix\n  rows: 4\n  cols: 1\n  dt: d\n  data: [5., 5., 4., 3.]\n"
    "cam_d: !!opencv-matrix\n  rows: 4\n  cols: 1\n  dt: d\n  data: [0., 0., 0., 0.]\n"
    "T_ItoC: !!opencv-matrix\n  rows: 4\n  cols: 4\n  dt: d\n"
    "  data: [1., 0., 0., 0.1, 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1.]\n"
    "timeshift_CtoI: 0.002\n";

/// A CID-SIMS folder: `frames` 8x6 frames at 30 Hz from t0, IMU at 200 Hz over the same span.
inline void write_cid_sims(const std::string& dir, int frames, double t0 = 1000.0) {
  std::filesystem::create_directories(dir + "/color");
  std::filesystem::create_directories(dir + "/depth");
  std::ofstream assoc(dir + "/associations.txt");
  for (int i = 0; i < frames; ++i) {
    const std::string t = stamp(t0 + i / 30.0);
    write_images(dir, "color/" + t + ".png", "depth/" + t + ".png", i, 8, 6);
    assoc << t << " color/" << t << ".png " << t << " depth/" << t << ".png\n";
  }
  std::ofstream imu(dir + "/imu.txt");
  imu << "# t gx gy gz ax ay az\n";
  const int samples = static_cast<int>(frames / 30.0 * 200.0) + 1;
  for (int k = 0; k < samples; ++k) {
    imu << stamp(t0 - 0.01 + k / 200.0) << " 0.1 0.2 0.3 " << k << " 0 9.81\n";
  }
  std::ofstream(dir + "/calibration.yaml") << kCidCalibration;
  std::ofstream(dir + "/groundtruth.txt") << stamp(t0) << " 0 0 0 0 0 0 1\n";
}

}  // namespace pgdvio::testing
