#pragma once
// Writes ROS1 bags in the VCU-RVI layout with known contents, for the bag source's tests and for
// measuring its memory on long recordings. The interface has no ROS types (C++20 callers).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>

#include "pgdvio/core/time.hpp"

namespace pgdvio::testing {

struct SyntheticBagSpec {
  int frames = 10;                   ///< color/depth pairs written
  int width = 8;                     ///< image width, pixels
  int height = 6;                    ///< image height, pixels
  Timestamp t0 = 1'000 * kNanosPerSecond;  ///< stamp of the first frame and first IMU sample, ns
  Timestamp frame_period = 33'333'333;     ///< ns (30 Hz, as VCU-RVI)
  Timestamp imu_period = 10'000'000;       ///< ns (100 Hz, as VCU-RVI)
  Timestamp depth_offset = 0;        ///< depth stamp minus color stamp, ns
  /// rgb8 | bgr8 | mono8 (sensor_msgs/Image) or png | jpeg (sensor_msgs/CompressedImage).
  std::string color_encoding = "rgb8";
  /// 16UC1 | 32FC1 (Image) or png | compressedDepth (CompressedImage, 16-bit millimetres).
  std::string depth_encoding = "16UC1";
  std::string color_topic = "/cam0/color";
  std::string depth_topic = "/cam0/depth";
  std::string imu_topic = "/imu";
  bool write_imu = true;
  /// Also write /cam0/camera_info (sensor_msgs/CameraInfo, plumb_bob: fx 7.5, fy 7.25, cx 3.5,
  /// cy 2.5, k1 0.01, k2 -0.002) once before the images.
  bool camera_info = false;
  /// Chunk compression: none | lz4 | bz2.
  std::string compression = "none";
};

/// Color of pixel (x, y) in frame i, as R, G, B.
std::array<std::uint8_t, 3> synthetic_rgb(int i, int x, int y);
/// Depth of pixel (x, y) in frame i, millimetres; 0 (no measurement) on pixel (0, 0).
std::uint16_t synthetic_depth_mm(int i, int x, int y);
/// Angular rate of IMU sample j, rad/s.
Eigen::Vector3d synthetic_gyro(int j);
/// Acceleration of IMU sample j as the VCU-RVI IMU reports it: units of g, sign flipped.
Eigen::Vector3d synthetic_accel_g(int j);

/// Number of IMU samples written: those up to the last frame's stamp.
int synthetic_imu_count(const SyntheticBagSpec& spec);

void write_synthetic_bag(const std::string& path, const SyntheticBagSpec& spec);

}  // namespace pgdvio::testing
