#pragma once
// Writers of ROS 2 bags for the tests, from the format documents: CDR messages
// (sensor_msgs/msg/Image, CompressedImage, Imu, CameraInfo), rosbag2's sqlite3 schema, MCAP
// (chunked, with zstd or lz4 compression, with or without a summary), and metadata.yaml.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "pgdvio/core/time.hpp"

namespace pgdvio::testing {

/// CDR serialization (little endian, 4-byte encapsulation header, XCDR1 alignment).
class CdrWriter {
 public:
  CdrWriter() : buf_{0x00, 0x01, 0x00, 0x00} {}
  void u8(std::uint8_t v) { buf_.push_back(v); }
  void u32(std::uint32_t v) { put(v); }
  void i32(std::int32_t v) { put(v); }
  void f64(double v) { put(v); }
  void string(const std::string& s);
  void bytes(const std::vector<std::uint8_t>& b);
  void header(Timestamp t, const std::string& frame_id);
  const std::vector<std::uint8_t>& data() const { return buf_; }

 private:
  template <class T>
  void put(T v) {
    while ((buf_.size() - 4) % sizeof(T) != 0) buf_.push_back(0);
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    buf_.insert(buf_.end(), p, p + sizeof(T));
  }
  std::vector<std::uint8_t> buf_;
};

/// sensor_msgs/msg/Image of `m` (continuous rows) with `encoding`.
std::vector<std::uint8_t> cdr_image(Timestamp t, const cv::Mat& m, const std::string& encoding);
std::vector<std::uint8_t> cdr_compressed_image(Timestamp t, const std::string& format,
                                               const std::vector<std::uint8_t>& data);
std::vector<std::uint8_t> cdr_imu(Timestamp t, const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel);
std::vector<std::uint8_t> cdr_camera_info(Timestamp t, int width, int height, const std::string& model,
                                          const std::vector<double>& d, double fx, double fy, double cx,
                                          double cy);

/// A ROS 2 bag being written: topics, then messages in record order.
class Ros2BagWriter {
 public:
  virtual ~Ros2BagWriter() = default;
  virtual void add_topic(const std::string& name, const std::string& type) = 0;
  /// `t`: the recorder's receive time (rosbag2 timestamp / MCAP log_time), ns.
  virtual void write(const std::string& topic, Timestamp t, const std::vector<std::uint8_t>& cdr) = 0;
  virtual void close() = 0;
};

std::unique_ptr<Ros2BagWriter> make_db3_writer(const std::string& file);

struct McapOptions {
  std::string compression = "zstd";  ///< "", "zstd" or "lz4"
  std::size_t chunk_bytes = 4096;    ///< a chunk is closed once its records exceed this
  bool summary = true;               ///< write the summary section (Schema, Channel, Statistics)
  bool crc = true;                   ///< store the chunks' CRC
};
std::unique_ptr<Ros2BagWriter> make_mcap_writer(const std::string& file, const McapOptions& options = {});

/// rosbag2's metadata.yaml in `dir` for the given storage files (names relative to dir).
void write_metadata_yaml(const std::string& dir, const std::string& storage,
                         const std::vector<std::string>& files);

/// Contents of the synthetic ROS 2 bags: as the ROS1 synthetic bag (synthetic_rgb,
/// synthetic_depth_mm, synthetic_gyro; accel in m/s² = synthetic_accel_g * -9.81).
struct SyntheticRos2Spec {
  int frames = 6;
  int width = 8;
  int height = 6;
  Timestamp t0 = 1'000 * kNanosPerSecond;
  Timestamp frame_period = 33'333'333;
  Timestamp imu_period = 5'000'000;
  std::string color = "rgb8";     ///< rgb8 | bgr8 | png (CompressedImage)
  std::string depth = "16UC1";    ///< 16UC1 (mm) | 32FC1 (m) | png (CompressedImage, mm)
  bool separate_accel = false;    ///< gyro on /imu, accel on /accel at accel_period
  Timestamp accel_period = 16'000'000;
  bool camera_info = true;        ///< also write /cam0/camera_info (once, before the images)
};
/// Writes the synthetic sequence through `w` (topics /cam0/color, /cam0/depth, /imu, ...).
void write_synthetic_ros2(Ros2BagWriter& w, const SyntheticRos2Spec& spec);
/// The accelerometer of the synthetic sequence at time t (m/s²), linear in t.
Eigen::Vector3d synthetic_accel_at(Timestamp t);

}  // namespace pgdvio::testing
