#pragma once
// CDR (the OMG serialization ROS 2 bags store, XCDR1 with a 4-byte encapsulation header) and the
// sensor_msgs types the ROS 2 readers need. Both the .db3 and the .mcap reader decode here.
#include <cstdint>
#include <string>
#include <vector>

#include "camera_info.hpp"
#include "rgbd_imu_stream.hpp"

namespace pgdvio::ros2 {

using ros_common::MessageRef;

/// Reads one CDR-serialized message: primitives aligned to their size from the end of the
/// encapsulation header, in the byte order that header names. Every read is bounds-checked and
/// fails through `ref` ("truncated message ...") when the data end early.
class CdrReader {
 public:
  CdrReader(const std::vector<std::uint8_t>& bytes, const MessageRef& ref);

  std::uint8_t u8();
  std::uint32_t u32();
  std::int32_t i32();
  double f64();
  std::string string();
  std::vector<std::uint8_t> u8_sequence();
  std::vector<double> f64_sequence();
  /// std_msgs/Header: builtin_interfaces/Time stamp (int32 sec, uint32 nanosec) + frame_id.
  Timestamp header();

 private:
  void align(std::size_t n);
  const std::uint8_t* take(std::size_t n);
  template <class T>
  T primitive();

  const std::vector<std::uint8_t>& bytes_;
  const MessageRef& ref_;
  std::size_t pos_ = 4;  ///< after the encapsulation header; alignment counts from here
  bool swap_ = false;    ///< data byte order differs from the host's
};

// The message types by their ROS 2 names ("pkg/msg/Type"), as bags list them.
inline constexpr const char* kImageType = "sensor_msgs/msg/Image";
inline constexpr const char* kCompressedImageType = "sensor_msgs/msg/CompressedImage";
inline constexpr const char* kImuType = "sensor_msgs/msg/Imu";
inline constexpr const char* kCameraInfoType = "sensor_msgs/msg/CameraInfo";

/// sensor_msgs/msg/Image -> raw image (its stamp in `t`).
ros_common::ImageMessage decode_image(const std::vector<std::uint8_t>& cdr, const MessageRef& ref);
/// sensor_msgs/msg/CompressedImage -> compressed image.
ros_common::ImageMessage decode_compressed_image(const std::vector<std::uint8_t>& cdr, const MessageRef& ref);
/// sensor_msgs/msg/Imu -> angular velocity and linear acceleration (orientation ignored).
ros_common::ImuMessage decode_imu(const std::vector<std::uint8_t>& cdr, const MessageRef& ref);
/// sensor_msgs/msg/CameraInfo -> size, distortion and K.
ros_common::CameraInfo decode_camera_info(const std::vector<std::uint8_t>& cdr, const MessageRef& ref);

}  // namespace pgdvio::ros2
