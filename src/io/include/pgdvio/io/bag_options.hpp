#pragma once
// Options of the ROS1 bag dataset source (VCU-RVI and user recordings).
#include <string>

namespace pgdvio {

struct BagOptions {
  /// Color image topic (sensor_msgs/Image rgb8|bgr8|mono8, or sensor_msgs/CompressedImage).
  std::string color_topic = "/cam0/color";
  /// Registered depth topic (sensor_msgs/Image 16UC1 mm | 32FC1 m, or CompressedImage 16-bit PNG).
  std::string depth_topic = "/cam0/depth";
  /// IMU topic (sensor_msgs/Imu); empty = read no IMU (frames only).
  std::string imu_topic = "/imu";
  /// Factor applied to the IMU's linear acceleration to get m/s² (VCU-RVI: -9.81, g units, sign flipped).
  double accel_scale = 1.0;
  /// Largest stamp difference between a color image and the depth image paired with it, s.
  double max_pair_dt = 0.01;

  template <class V>
  void visit(V& v) {
    v("color_topic", color_topic, "color image topic (sensor_msgs/Image or CompressedImage)");
    v("depth_topic", depth_topic, "registered depth topic (16UC1 mm, 32FC1 m, or 16-bit PNG)");
    v("imu_topic", imu_topic, "IMU topic (sensor_msgs/Imu); empty = no IMU");
    v("accel_scale", accel_scale, "factor from the IMU's acceleration units to m/s² (VCU-RVI: -9.81)");
    v("max_pair_dt", max_pair_dt, "largest color-depth stamp difference for a pair, s");
  }
};

}  // namespace pgdvio
