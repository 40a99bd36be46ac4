#pragma once
// ROS 2 bag dataset source: rosbag2 folders (metadata.yaml + storage files), or a bare .db3
// (sqlite3) or .mcap file, read without a ROS installation. Topics are configured as for ROS1
// bags (BagOptions); messages are CDR-serialized sensor_msgs/msg/Image, CompressedImage, Imu and
// CameraInfo.
#include <memory>
#include <string>
#include <vector>

#include "pgdvio/core/dataset_source.hpp"
#include "pgdvio/io/bag_options.hpp"

namespace pgdvio {

/// True for a .db3 or .mcap file, or a folder holding a rosbag2 metadata.yaml.
bool is_ros2_bag(const std::string& path);

/// A topic of a ROS 2 bag, for `pgdvio info`.
struct Ros2TopicSummary {
  std::string name;
  std::string type;
  long count = -1;  ///< -1 = unknown
};

/// The storage ("sqlite3" or "mcap"), its files, and the topics of the bag at `path`.
struct Ros2BagSummary {
  std::string storage;
  std::vector<std::string> files;
  std::vector<Ros2TopicSummary> topics;
};
Ros2BagSummary ros2_bag_summary(const std::string& path);

/// Streams the bag's color, depth and IMU topics in stamp order, like BagSource: each topic is read
/// with its own cursor in record order and only the next messages are held, pairing and ordering
/// are RgbdImuStream's (src/io/ros_common). A folder's split files are read one after the other.
///
/// Bad input raises InputError "FILE: ...": not a bag, a damaged file (sqlite3 or MCAP errors,
/// truncated CDR), a topic missing (the message lists those present) or of the wrong type, a
/// serialization other than cdr, and the stream's own errors (encodings, stamps, sizes).
std::unique_ptr<DatasetSource> open_ros2_source(const std::string& path, const BagOptions& options,
                                                const SensorCalibration& calib,
                                                double depth_units_per_metre = 1000.0);

/// The intrinsics in the first sensor_msgs/msg/CameraInfo message of `topic`.
CameraModel ros2_camera_info(const std::string& path, const std::string& topic);

}  // namespace pgdvio
