#pragma once
// RealSense SDK recordings (.bag from the RealSense Viewer, rs-record or rs2::recorder): ROS1 bags
// with the SDK's own layout, read with no topic configuration.
//   /device_0/sensor_<s>/<Stream>_<i>/image/data        sensor_msgs/Image (Color_0, Depth_0)
//   /device_0/sensor_<s>/<Stream>_<i>/info/camera_info  sensor_msgs/CameraInfo (SDK distortion names)
//   /device_0/sensor_<s>/<Stream>_<i>/tf/<group>        geometry_msgs/Transform: the group's
//                                                       reference stream -> this stream
//   /device_0/sensor_<s>/Gyro_0/imu/data, .../Accel_0/imu/data   sensor_msgs/Imu, separate rates
//   /device_0/sensor_<s>/option/Depth Units/value       std_msgs/Float32, metres per depth unit
// Depth is stored in the depth camera; the source registers it to the color camera.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "pgdvio/core/camera.hpp"

namespace pgdvio {

struct RealSenseRecording {
  std::string color_topic;
  std::string depth_topic;
  std::string gyro_topic;   ///< empty when the recording has no motion streams
  std::string accel_topic;  ///< empty when the recording has no motion streams
  CameraModel color_camera;
  CameraModel depth_camera;
  Eigen::Matrix3d R_DtoC = Eigen::Matrix3d::Identity();  ///< depth camera -> color camera
  Eigen::Vector3d p_DinC = Eigen::Vector3d::Zero();      ///< depth camera's origin in {C}, m
  Eigen::Matrix3d R_ItoC = Eigen::Matrix3d::Identity();  ///< IMU (gyro stream) -> color camera
  Eigen::Vector3d p_IinC = Eigen::Vector3d::Zero();      ///< IMU's origin in {C}, m
  double depth_unit_m = 0.001;      ///< metres per raw depth unit
  bool depth_unit_from_file = false;  ///< false: the file has no Depth Units option; 1 mm assumed
  /// What was found and assumed, one line each, for `pgdvio info`.
  std::vector<std::string> notes;
};

/// True when the bag holds RealSense SDK image topics (/device_N/sensor_N/<Stream>_N/image/data).
/// InputError when the file cannot be read as a bag.
bool is_realsense_bag(const std::string& path);

/// The streams and calibration of a RealSense recording: the first Color and Depth streams, the
/// Gyro and Accel streams if any, their intrinsics and extrinsics. InputError "FILE: ..." when a
/// stream, its camera_info or its tf is missing or unusable (the message names what is there).
RealSenseRecording probe_realsense_bag(const std::string& path);

}  // namespace pgdvio
