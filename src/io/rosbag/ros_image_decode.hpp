#pragma once
// Conversion of sensor_msgs images to the cv::Mat layouts of RgbdFrame (internal, C++17 only).
// Every function throws InputError(file, 0, "topic ...: ...") when the message cannot be used.
#include <opencv2/core/mat.hpp>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <string>

namespace pgdvio::rosbag_io {

/// Where a message came from, for error messages: "FILE: topic T message N: ...".
struct MessageRef {
  const std::string& file;
  const std::string& topic;
  long index;  ///< 0-based position of the message within its topic
  [[noreturn]] void fail(const std::string& what) const;
};

/// rgb8, bgr8, rgba8, bgra8 -> CV_8UC3 BGR; mono8 -> CV_8UC1.
cv::Mat decode_color(const sensor_msgs::Image& msg, const MessageRef& ref);
/// JPEG or PNG -> CV_8UC3 BGR (CV_8UC1 when the format names a mono source encoding).
cv::Mat decode_color(const sensor_msgs::CompressedImage& msg, const MessageRef& ref);
/// 16UC1/mono16 (millimetres) or 32FC1 (metres) -> CV_32FC1 metres, 0 where invalid.
cv::Mat decode_depth(const sensor_msgs::Image& msg, const MessageRef& ref);
/// 16-bit PNG (millimetres), or the compressedDepth format (16UC1 PNG, or 32FC1 quantized
/// inverse depth) -> CV_32FC1 metres, 0 where invalid.
cv::Mat decode_depth(const sensor_msgs::CompressedImage& msg, const MessageRef& ref);

/// Cheap checks run when a message is read (before decoding), so a wrong encoding is reported
/// when the bag is opened rather than deep into a run.
void check_color_encoding(const sensor_msgs::Image& msg, const MessageRef& ref);
void check_depth_encoding(const sensor_msgs::Image& msg, const MessageRef& ref);
void check_depth_format(const sensor_msgs::CompressedImage& msg, const MessageRef& ref);

}  // namespace pgdvio::rosbag_io
