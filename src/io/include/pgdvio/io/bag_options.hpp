#pragma once
// Options of the ROS recording sources (ROS1 bags, ROS 2 .db3 and .mcap bags): which topics
// hold what. RealSense SDK recordings need none of them (their layout is fixed).
#include <string>

namespace pgdvio {

struct BagOptions {
  /// Color image topic (sensor_msgs/Image rgb8|bgr8|mono8, or sensor_msgs/CompressedImage).
  std::string color_topic = "/cam0/color";
  /// Registered depth topic (sensor_msgs/Image 16UC1 mm | 32FC1 m, or CompressedImage 16-bit PNG).
  std::string depth_topic = "/cam0/depth";
  /// IMU topic (sensor_msgs/Imu); empty = read no IMU (frames only).
  std::string imu_topic = "/imu";
  /// Separate accelerometer topic (sensor_msgs/Imu, linear_acceleration only), as realsense-ros
  /// publishes without unite_imu_method; then imu_topic holds the gyroscope and the two are merged
  /// onto the gyroscope's stamps by linear interpolation. Empty = acceleration is in imu_topic.
  std::string accel_topic;
  /// sensor_msgs/CameraInfo topic of the color camera: its first message gives the intrinsics
  /// (size, K, plumb_bob or equidistant D). Empty = intrinsics from the config.
  std::string camera_info_topic;
  /// Factor applied to the IMU's linear acceleration to get m/s² (VCU-RVI: -9.81, g units, sign flipped).
  double accel_scale = 1.0;
  /// Largest stamp difference between a color image and the depth image paired with it, s.
  double max_pair_dt = 0.01;

  template <class V>
  void visit(V& v) {
    v("color_topic", color_topic, "color image topic (sensor_msgs/Image or CompressedImage)");
    v("depth_topic", depth_topic, "registered depth topic (16UC1 mm, 32FC1 m, or 16-bit PNG)");
    v("imu_topic", imu_topic, "IMU topic (sensor_msgs/Imu); empty = no IMU");
    v("accel_topic", accel_topic,
      "separate accelerometer topic (sensor_msgs/Imu), merged onto imu_topic's gyroscope stamps; "
      "empty = acceleration in imu_topic");
    v("camera_info_topic", camera_info_topic,
      "color sensor_msgs/CameraInfo topic giving the intrinsics; empty = from the config");
    v("accel_scale", accel_scale, "factor from the IMU's acceleration units to m/s² (VCU-RVI: -9.81)");
    v("max_pair_dt", max_pair_dt, "largest color-depth stamp difference for a pair, s");
  }
};

/// What a ROS recording source skipped or substituted while streaming (reported in the run summary).
struct BagStats {
  long frames = 0;          ///< RGB-D frames delivered
  long imu_samples = 0;     ///< IMU samples delivered
  long unpaired_color = 0;  ///< color images without a depth image within max_pair_dt (dropped)
  long unpaired_depth = 0;  ///< depth images without a color image within max_pair_dt (dropped)
  long zero_stamps = 0;     ///< messages whose header stamp was 0; their bag time was used instead
  long imu_unmerged = 0;    ///< gyroscope samples outside the accelerometer's span (dropped)
};

}  // namespace pgdvio
