#include "ros_image.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "pgdvio/core/error.hpp"

namespace pgdvio::ros_common {
namespace {

constexpr bool kHostBigEndian = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;
// compressed_depth_image_transport prefixes its PNG with {int32 format; float depthParam[2]}.
constexpr std::size_t kCompressedDepthHeaderBytes = 12;
constexpr std::array<std::uint8_t, 8> kPngSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

bool contains(const std::string& haystack, const char* needle) {
  return haystack.find(needle) != std::string::npos;
}

/// The source encoding of a CompressedImage format "<encoding>; <codec> compressed ...".
std::string source_encoding(const std::string& format_lower) {
  std::string enc = format_lower.substr(0, format_lower.find(';'));
  enc.erase(std::remove_if(enc.begin(), enc.end(), [](unsigned char c) { return std::isspace(c); }),
            enc.end());
  return enc;
}

bool is_png_at(const std::vector<std::uint8_t>& data, std::size_t offset) {
  return data.size() >= offset + kPngSignature.size() &&
         std::equal(kPngSignature.begin(), kPngSignature.end(), data.begin() + offset);
}

std::string describe(const cv::Mat& m) {
  return std::to_string(8 * m.elemSize1()) + "-bit " + std::to_string(m.channels()) + "-channel";
}

/// Checks that width, height and step fit the data of a raw image with `bytes_per_pixel`.
void check_layout(const RawImage& msg, std::size_t bytes_per_pixel, const MessageRef& ref) {
  if (msg.width == 0 || msg.height == 0) ref.fail("image has size 0");
  if (msg.step < msg.width * bytes_per_pixel)
    ref.fail("row step " + std::to_string(msg.step) + " is shorter than width " +
             std::to_string(msg.width) + " x " + std::to_string(bytes_per_pixel) + " bytes");
  if (msg.data.size() < static_cast<std::size_t>(msg.step) * msg.height)
    ref.fail("image data has " + std::to_string(msg.data.size()) + " bytes, expected " +
             std::to_string(static_cast<std::size_t>(msg.step) * msg.height));
}

/// Reads element x of row y of a raw image as T, swapping bytes if the image's order is not ours.
template <class T>
T element(const RawImage& msg, std::uint32_t y, std::uint32_t x) {
  std::array<std::uint8_t, sizeof(T)> bytes;
  std::memcpy(bytes.data(), msg.data.data() + static_cast<std::size_t>(y) * msg.step + x * sizeof(T),
              sizeof(T));
  if (static_cast<bool>(msg.is_bigendian) != kHostBigEndian) std::reverse(bytes.begin(), bytes.end());
  T value;
  std::memcpy(&value, bytes.data(), sizeof(T));
  return value;
}

float units_to_metres(std::uint16_t raw, double units_per_metre) {
  return static_cast<float>(static_cast<double>(raw) / units_per_metre);
}

/// 16-bit depth units -> metres; 0 stays 0 (no measurement).
cv::Mat depth_from_units(const cv::Mat& raw, double units_per_metre) {
  cv::Mat metres(raw.rows, raw.cols, CV_32FC1);
  for (int y = 0; y < raw.rows; ++y) {
    const auto* in = raw.ptr<std::uint16_t>(y);
    auto* out = metres.ptr<float>(y);
    for (int x = 0; x < raw.cols; ++x) out[x] = units_to_metres(in[x], units_per_metre);
  }
  return metres;
}

/// compressedDepth 32FC1: the PNG holds q = A / z + B quantized; z = A / (q - B), q = 0 invalid.
cv::Mat depth_from_inverse(const cv::Mat& q, float quant_a, float quant_b) {
  cv::Mat metres(q.rows, q.cols, CV_32FC1);
  for (int y = 0; y < q.rows; ++y) {
    const auto* in = q.ptr<std::uint16_t>(y);
    auto* out = metres.ptr<float>(y);
    for (int x = 0; x < q.cols; ++x) {
      const float z = in[x] == 0 ? 0.0f : quant_a / (static_cast<float>(in[x]) - quant_b);
      out[x] = std::isfinite(z) && z > 0.0f ? z : 0.0f;
    }
  }
  return metres;
}

cv::Mat decode_png16(const std::vector<std::uint8_t>& data, std::size_t offset, const MessageRef& ref) {
  const cv::Mat buffer(1, static_cast<int>(data.size() - offset), CV_8UC1,
                       const_cast<std::uint8_t*>(data.data() + offset));
  const cv::Mat image = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
  if (image.empty()) ref.fail("cannot decode the compressed depth image");
  if (image.type() != CV_16UC1)
    ref.fail("depth image is not a 16-bit single-channel PNG (it is " + describe(image) + ")");
  return image;
}

cv::Mat decode_compressed_depth(const CompressedImage& msg, const std::string& format,
                                double units_per_metre, const MessageRef& ref) {
  // Older publishers wrote the bare PNG; current ones put the 12-byte header first.
  const bool has_header = !is_png_at(msg.data, 0) && is_png_at(msg.data, kCompressedDepthHeaderBytes);
  const std::size_t offset = has_header ? kCompressedDepthHeaderBytes : 0;
  const cv::Mat png = decode_png16(msg.data, offset, ref);
  const std::string enc = source_encoding(format);
  if (enc != "32fc1") return depth_from_units(png, units_per_metre);
  if (!has_header) ref.fail("compressedDepth 32FC1 image has no quantization header");
  float quant[2];
  std::memcpy(quant, msg.data.data() + sizeof(std::int32_t), sizeof(quant));
  return depth_from_inverse(png, quant[0], quant[1]);
}

}  // namespace

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
    else if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
  return s;
}

void MessageRef::fail(const std::string& what) const {
  throw InputError(file, 0, "topic " + topic + " message " + std::to_string(index) + ": " + what);
}

void check_color_encoding(const RawImage& msg, const MessageRef& ref) {
  const std::string& e = msg.encoding;
  if (e != "rgb8" && e != "bgr8" && e != "rgba8" && e != "bgra8" && e != "mono8")
    ref.fail("encoding '" + e + "' is not a color encoding (rgb8, bgr8, rgba8, bgra8, mono8)");
}

void check_depth_encoding(const RawImage& msg, const MessageRef& ref) {
  const std::string& e = msg.encoding;
  if (e != "16UC1" && e != "mono16" && e != "32FC1")
    ref.fail("encoding '" + e + "' is not a depth encoding (16UC1 in mm, 32FC1 in m)");
}

void check_depth_format(const CompressedImage& msg, const MessageRef& ref) {
  const std::string format = lower(msg.format);
  if (contains(format, "jpeg") || contains(format, "jpg"))
    ref.fail("format '" + msg.format + "' is lossy and cannot carry depth (expected 16-bit PNG)");
  if (contains(format, "rvl"))
    ref.fail("format '" + msg.format + "' is not supported (expected PNG or compressedDepth png)");
}

cv::Mat decode_color(const RawImage& msg, const MessageRef& ref) {
  check_color_encoding(msg, ref);
  const std::string& e = msg.encoding;
  const int channels = e == "mono8" ? 1 : (e == "rgba8" || e == "bgra8") ? 4 : 3;
  check_layout(msg, channels, ref);
  const cv::Mat view(static_cast<int>(msg.height), static_cast<int>(msg.width), CV_8UC(channels),
                     const_cast<std::uint8_t*>(msg.data.data()), msg.step);
  cv::Mat out;
  if (e == "rgb8") cv::cvtColor(view, out, cv::COLOR_RGB2BGR);
  else if (e == "rgba8") cv::cvtColor(view, out, cv::COLOR_RGBA2BGR);
  else if (e == "bgra8") cv::cvtColor(view, out, cv::COLOR_BGRA2BGR);
  else out = view.clone();  // bgr8, mono8: already in the frame's layout
  return out;
}

cv::Mat decode_color(const CompressedImage& msg, const MessageRef& ref) {
  const std::string format = lower(msg.format);
  if (contains(format, "compresseddepth"))
    ref.fail("format '" + msg.format + "' is a depth format, not a color image");
  const std::string enc = source_encoding(format);
  const bool mono = enc == "mono8" || enc == "8uc1";
  if (msg.data.empty()) ref.fail("compressed image has no data");
  const cv::Mat buffer(1, static_cast<int>(msg.data.size()), CV_8UC1,
                       const_cast<std::uint8_t*>(msg.data.data()));
  // image_transport's compressed publisher stores color as BGR, which is what imdecode returns.
  cv::Mat out = cv::imdecode(buffer, mono ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
  if (out.empty()) ref.fail("cannot decode the compressed image (format '" + msg.format + "')");
  return out;
}

cv::Mat decode_depth(const RawImage& msg, double units_per_metre, const MessageRef& ref) {
  check_depth_encoding(msg, ref);
  const bool metres = msg.encoding == "32FC1";
  check_layout(msg, metres ? sizeof(float) : sizeof(std::uint16_t), ref);
  cv::Mat out(static_cast<int>(msg.height), static_cast<int>(msg.width), CV_32FC1);
  for (std::uint32_t y = 0; y < msg.height; ++y) {
    auto* row = out.ptr<float>(static_cast<int>(y));
    for (std::uint32_t x = 0; x < msg.width; ++x) {
      if (!metres) {
        row[x] = units_to_metres(element<std::uint16_t>(msg, y, x), units_per_metre);
      } else {
        const float z = element<float>(msg, y, x);
        row[x] = std::isfinite(z) && z > 0.0f ? z : 0.0f;  // NaN/inf/negative = no measurement
      }
    }
  }
  return out;
}

cv::Mat decode_depth(const CompressedImage& msg, double units_per_metre, const MessageRef& ref) {
  check_depth_format(msg, ref);
  const std::string format = lower(msg.format);
  if (msg.data.empty()) ref.fail("compressed depth image has no data");
  if (contains(format, "compresseddepth"))
    return decode_compressed_depth(msg, format, units_per_metre, ref);
  return depth_from_units(decode_png16(msg.data, 0, ref), units_per_metre);
}

}  // namespace pgdvio::ros_common
