#include "cdr.hpp"

#include <algorithm>
#include <cstring>

namespace pgdvio::ros2 {
namespace {

constexpr std::size_t kEncapsulationBytes = 4;
constexpr bool kHostBigEndian = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;
// Encapsulation identifiers (second byte; the first is 0): plain CDR, big or little endian.
constexpr std::uint8_t kCdrBigEndian = 0x00;
constexpr std::uint8_t kCdrLittleEndian = 0x01;
constexpr std::size_t kImuCovarianceEntries = 9;

}  // namespace

CdrReader::CdrReader(const std::vector<std::uint8_t>& bytes, const MessageRef& ref)
    : bytes_(bytes), ref_(ref) {
  if (bytes.size() < kEncapsulationBytes) ref.fail("message of " + std::to_string(bytes.size()) + " bytes has no CDR header");
  if (bytes[0] != 0 || (bytes[1] != kCdrBigEndian && bytes[1] != kCdrLittleEndian))
    ref.fail("unsupported CDR encapsulation " + std::to_string(bytes[0]) + "," + std::to_string(bytes[1]) +
             " (expected plain CDR, as ROS 2 writes)");
  swap_ = (bytes[1] == kCdrBigEndian) != kHostBigEndian;
}

void CdrReader::align(std::size_t n) {
  const std::size_t offset = pos_ - kEncapsulationBytes;
  const std::size_t pad = (n - offset % n) % n;
  take(pad);
}

const std::uint8_t* CdrReader::take(std::size_t n) {
  if (n > bytes_.size() - pos_)
    ref_.fail("truncated message: CDR data end at byte " + std::to_string(bytes_.size()) + ", " +
              std::to_string(n) + " more needed at byte " + std::to_string(pos_));
  const std::uint8_t* p = bytes_.data() + pos_;
  pos_ += n;
  return p;
}

template <class T>
T CdrReader::primitive() {
  align(sizeof(T));
  std::uint8_t b[sizeof(T)];
  std::memcpy(b, take(sizeof(T)), sizeof(T));
  if (swap_) std::reverse(b, b + sizeof(T));
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

std::uint8_t CdrReader::u8() { return *take(1); }
std::uint32_t CdrReader::u32() { return primitive<std::uint32_t>(); }
std::int32_t CdrReader::i32() { return primitive<std::int32_t>(); }
double CdrReader::f64() { return primitive<double>(); }

std::string CdrReader::string() {
  const std::uint32_t n = u32();  // length including the terminating NUL
  const std::uint8_t* p = take(n);
  std::string s(reinterpret_cast<const char*>(p), n);
  if (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

std::vector<std::uint8_t> CdrReader::u8_sequence() {
  const std::uint32_t n = u32();
  const std::uint8_t* p = take(n);
  return std::vector<std::uint8_t>(p, p + n);
}

std::vector<double> CdrReader::f64_sequence() {
  const std::uint32_t n = u32();
  if (n > (bytes_.size() - pos_) / sizeof(double)) take(static_cast<std::size_t>(n) * sizeof(double));
  std::vector<double> v(n);
  for (double& x : v) x = f64();
  return v;
}

Timestamp CdrReader::header() {
  const std::int32_t sec = i32();
  const std::uint32_t nanosec = u32();
  string();  // frame_id
  return static_cast<Timestamp>(sec) * kNanosPerSecond + static_cast<Timestamp>(nanosec);
}

ros_common::ImageMessage decode_image(const std::vector<std::uint8_t>& cdr, const MessageRef& ref) {
  CdrReader r(cdr, ref);
  ros_common::ImageMessage m;
  m.t = r.header();
  m.raw.height = r.u32();
  m.raw.width = r.u32();
  m.raw.encoding = r.string();
  m.raw.is_bigendian = r.u8();
  m.raw.step = r.u32();
  m.raw.data = r.u8_sequence();
  return m;
}

ros_common::ImageMessage decode_compressed_image(const std::vector<std::uint8_t>& cdr, const MessageRef& ref) {
  CdrReader r(cdr, ref);
  ros_common::ImageMessage m;
  m.t = r.header();
  m.compressed = true;
  m.jpeg_png.format = r.string();
  m.jpeg_png.data = r.u8_sequence();
  return m;
}

ros_common::ImuMessage decode_imu(const std::vector<std::uint8_t>& cdr, const MessageRef& ref) {
  CdrReader r(cdr, ref);
  ros_common::ImuMessage m;
  m.t = r.header();
  for (int k = 0; k < 4; ++k) r.f64();  // orientation quaternion
  for (std::size_t k = 0; k < kImuCovarianceEntries; ++k) r.f64();
  for (int k = 0; k < 3; ++k) m.gyro(k) = r.f64();
  for (std::size_t k = 0; k < kImuCovarianceEntries; ++k) r.f64();
  for (int k = 0; k < 3; ++k) m.accel(k) = r.f64();
  for (std::size_t k = 0; k < kImuCovarianceEntries; ++k) r.f64();
  return m;
}

ros_common::CameraInfo decode_camera_info(const std::vector<std::uint8_t>& cdr, const MessageRef& ref) {
  CdrReader r(cdr, ref);
  ros_common::CameraInfo info;
  r.header();
  info.height = r.u32();
  info.width = r.u32();
  info.distortion_model = r.string();
  info.d = r.f64_sequence();
  for (double& k : info.k) k = r.f64();
  return info;  // r, p, binning and roi follow; the estimator does not use them
}

}  // namespace pgdvio::ros2
