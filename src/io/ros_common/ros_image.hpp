#pragma once
// sensor_msgs/Image and CompressedImage (ROS 1 and ROS 2 have the same fields) and their
// conversion to the cv::Mat layouts of RgbdFrame. No ROS types: the ROS1 bag source copies its
// messages into these, the ROS 2 readers decode CDR into them.
// Every function throws InputError(file, 0, "topic ...: ...") when the message cannot be used.
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace pgdvio::ros_common {

/// Where a message came from, for error messages: "FILE: topic T message N: ...".
struct MessageRef {
  const std::string& file;
  const std::string& topic;
  long index;  ///< 0-based position of the message within its topic
  [[noreturn]] void fail(const std::string& what) const;
};

/// Text from a recording or from library exceptions, made fit for a one-line message: texts may
/// span lines, and names in a damaged file may hold any byte (ROS names are ASCII).
std::string one_line(std::string s);

/// The fields of sensor_msgs/Image that images need (names as in the message).
struct RawImage {
  std::uint32_t height = 0;
  std::uint32_t width = 0;
  std::string encoding;
  std::uint8_t is_bigendian = 0;
  std::uint32_t step = 0;  ///< bytes per row
  std::vector<std::uint8_t> data;
};

/// The fields of sensor_msgs/CompressedImage that images need.
struct CompressedImage {
  std::string format;
  std::vector<std::uint8_t> data;
};

/// 16-bit depth in millimetres, the ROS convention (REP 118) and most drivers' output.
inline constexpr double kMillimetresPerMetre = 1000.0;

/// rgb8, bgr8, rgba8, bgra8 -> CV_8UC3 BGR; mono8 -> CV_8UC1.
cv::Mat decode_color(const RawImage& msg, const MessageRef& ref);
/// JPEG or PNG -> CV_8UC3 BGR (CV_8UC1 when the format names a mono source encoding).
cv::Mat decode_color(const CompressedImage& msg, const MessageRef& ref);
/// 16UC1/mono16 (`units_per_metre` raw units per metre) or 32FC1 (metres) -> CV_32FC1 metres,
/// 0 where invalid.
cv::Mat decode_depth(const RawImage& msg, double units_per_metre, const MessageRef& ref);
/// 16-bit PNG (raw units), or the compressedDepth format (16UC1 PNG, or 32FC1 quantized
/// inverse depth) -> CV_32FC1 metres, 0 where invalid.
cv::Mat decode_depth(const CompressedImage& msg, double units_per_metre, const MessageRef& ref);

/// Cheap checks run when a message is read (before decoding), so a wrong encoding is reported
/// when the bag is opened rather than deep into a run.
void check_color_encoding(const RawImage& msg, const MessageRef& ref);
void check_depth_encoding(const RawImage& msg, const MessageRef& ref);
void check_depth_format(const CompressedImage& msg, const MessageRef& ref);

}  // namespace pgdvio::ros_common
