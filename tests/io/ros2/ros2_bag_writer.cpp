#include "ros2_bag_writer.hpp"

#include <lz4frame.h>
#include <sqlite3.h>
#include <zstd.h>

#include <cstring>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "synthetic_bag.hpp"

namespace pgdvio::testing {

void CdrWriter::string(const std::string& s) {
  u32(static_cast<std::uint32_t>(s.size() + 1));
  buf_.insert(buf_.end(), s.begin(), s.end());
  buf_.push_back(0);
}

void CdrWriter::bytes(const std::vector<std::uint8_t>& b) {
  u32(static_cast<std::uint32_t>(b.size()));
  buf_.insert(buf_.end(), b.begin(), b.end());
}

void CdrWriter::header(Timestamp t, const std::string& frame_id) {
  i32(static_cast<std::int32_t>(t / kNanosPerSecond));
  u32(static_cast<std::uint32_t>(t % kNanosPerSecond));
  string(frame_id);
}

std::vector<std::uint8_t> cdr_image(Timestamp t, const cv::Mat& m, const std::string& encoding) {
  CdrWriter w;
  w.header(t, "cam0");
  w.u32(static_cast<std::uint32_t>(m.rows));
  w.u32(static_cast<std::uint32_t>(m.cols));
  w.string(encoding);
  w.u8(0);
  const auto step = static_cast<std::uint32_t>(m.cols * m.elemSize());
  w.u32(step);
  std::vector<std::uint8_t> data(static_cast<std::size_t>(step) * m.rows);
  for (int y = 0; y < m.rows; ++y) std::memcpy(&data[y * step], m.ptr(y), step);
  w.bytes(data);
  return w.data();
}

std::vector<std::uint8_t> cdr_compressed_image(Timestamp t, const std::string& format,
                                               const std::vector<std::uint8_t>& data) {
  CdrWriter w;
  w.header(t, "cam0");
  w.string(format);
  w.bytes(data);
  return w.data();
}

std::vector<std::uint8_t> cdr_imu(Timestamp t, const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel) {
  CdrWriter w;
  w.header(t, "imu");
  for (double q : {0.0, 0.0, 0.0, 1.0}) w.f64(q);
  for (int k = 0; k < 9; ++k) w.f64(k == 0 ? -1.0 : 0.0);  // orientation unknown
  for (int k = 0; k < 3; ++k) w.f64(gyro(k));
  for (int k = 0; k < 9; ++k) w.f64(0.0);
  for (int k = 0; k < 3; ++k) w.f64(accel(k));
  for (int k = 0; k < 9; ++k) w.f64(0.0);
  return w.data();
}

std::vector<std::uint8_t> cdr_camera_info(Timestamp t, int width, int height, const std::string& model,
                                          const std::vector<double>& d, double fx, double fy, double cx,
                                          double cy) {
  CdrWriter w;
  w.header(t, "cam0");
  w.u32(static_cast<std::uint32_t>(height));
  w.u32(static_cast<std::uint32_t>(width));
  w.string(model);
  w.u32(static_cast<std::uint32_t>(d.size()));
  for (double x : d) w.f64(x);
  for (double k : {fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0}) w.f64(k);
  for (double r : {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0}) w.f64(r);
  for (double p : {fx, 0.0, cx, 0.0, 0.0, fy, cy, 0.0, 0.0, 0.0, 1.0, 0.0}) w.f64(p);
  for (int k = 0; k < 6; ++k) w.u32(0);  // binning x/y, roi x/y/height/width
  w.u8(0);                               // roi.do_rectify
  return w.data();
}

namespace {

void sql(sqlite3* db, const char* text) {
  char* err = nullptr;
  if (sqlite3_exec(db, text, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string e = err ? err : "?";
    sqlite3_free(err);
    throw std::runtime_error("sqlite3: " + e);
  }
}

class Db3Writer final : public Ros2BagWriter {
 public:
  explicit Db3Writer(const std::string& file) {
    std::remove(file.c_str());
    if (sqlite3_open(file.c_str(), &db_) != SQLITE_OK) throw std::runtime_error("cannot create " + file);
    sql(db_, "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);"
             "INSERT INTO schema VALUES (4, 'jazzy');"
             "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,"
             " serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL,"
             " type_description_hash TEXT NOT NULL);"
             "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL,"
             " timestamp INTEGER NOT NULL, data BLOB NOT NULL);"
             "CREATE INDEX timestamp_idx ON messages (timestamp ASC);"
             "BEGIN;");
  }
  ~Db3Writer() override { close(); }

  void add_topic(const std::string& name, const std::string& type) override {
    sqlite3_stmt* s = nullptr;
    sqlite3_prepare_v2(db_, "INSERT INTO topics(name, type, serialization_format, offered_qos_profiles,"
                            " type_description_hash) VALUES (?, ?, 'cdr', '', '')", -1, &s, nullptr);
    sqlite3_bind_text(s, 1, name.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(s, 2, type.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_step(s);
    sqlite3_finalize(s);
    ids_[name] = sqlite3_last_insert_rowid(db_);
  }

  void write(const std::string& topic, Timestamp t, const std::vector<std::uint8_t>& cdr) override {
    sqlite3_stmt* s = nullptr;
    sqlite3_prepare_v2(db_, "INSERT INTO messages(topic_id, timestamp, data) VALUES (?, ?, ?)", -1, &s, nullptr);
    sqlite3_bind_int64(s, 1, ids_.at(topic));
    sqlite3_bind_int64(s, 2, t);
    sqlite3_bind_blob(s, 3, cdr.data(), static_cast<int>(cdr.size()), SQLITE_TRANSIENT);
    if (sqlite3_step(s) != SQLITE_DONE) throw std::runtime_error("sqlite3 insert failed");
    sqlite3_finalize(s);
  }

  void close() override {
    if (!db_) return;
    sql(db_, "COMMIT;");
    sqlite3_close(db_);
    db_ = nullptr;
  }

 private:
  sqlite3* db_ = nullptr;
  std::map<std::string, sqlite3_int64> ids_;
};

/// Little-endian record bytes.
struct Bytes {
  std::vector<std::uint8_t> b;
  template <class T>
  void uint(T v) {
    for (std::size_t k = 0; k < sizeof(T); ++k) b.push_back(static_cast<std::uint8_t>(v >> (8 * k)));
  }
  void string(const std::string& s) {
    uint<std::uint32_t>(static_cast<std::uint32_t>(s.size()));
    b.insert(b.end(), s.begin(), s.end());
  }
  void raw(const std::vector<std::uint8_t>& r) { b.insert(b.end(), r.begin(), r.end()); }
};

void record(std::vector<std::uint8_t>& out, std::uint8_t op, const Bytes& content) {
  Bytes r;
  r.uint<std::uint8_t>(op);
  r.uint<std::uint64_t>(content.b.size());
  out.insert(out.end(), r.b.begin(), r.b.end());
  out.insert(out.end(), content.b.begin(), content.b.end());
}

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

/// CRC-32 (IEEE, reflected 0xEDB88320), as the MCAP spec names for chunk CRCs; bit by bit, the
/// writer's speed does not matter.
std::uint32_t crc32_of(const std::vector<std::uint8_t>& data) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::uint8_t byte : data) {
    c ^= byte;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xFFFFFFFFu;
}

class McapWriter final : public Ros2BagWriter {
 public:
  McapWriter(const std::string& file, const McapOptions& o) : o_(o), file_(file, std::ios::binary) {
    out_.insert(out_.end(), kMagic, kMagic + 8);
    Bytes h;
    h.string("ros2");
    h.string("pgdvio tests");
    record(out_, 0x01, h);
  }
  ~McapWriter() override { close(); }

  void add_topic(const std::string& name, const std::string& type) override {
    const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
    channels_[name] = id;
    Bytes s;
    s.uint<std::uint16_t>(id);
    s.string(type);
    s.string("ros2msg");
    s.string("");  // the schema text is not needed to read CDR of known types
    Bytes c;
    c.uint<std::uint16_t>(id);
    c.uint<std::uint16_t>(id);
    c.string(name);
    c.string("cdr");
    c.uint<std::uint32_t>(0);  // empty metadata map
    schema_records_.push_back(s);
    channel_records_.push_back(c);
    record(out_, 0x03, s);
    record(out_, 0x04, c);
  }

  void write(const std::string& topic, Timestamp t, const std::vector<std::uint8_t>& cdr) override {
    const std::uint16_t id = channels_.at(topic);
    Bytes m;
    m.uint<std::uint16_t>(id);
    m.uint<std::uint32_t>(sequence_++);
    m.uint<std::uint64_t>(static_cast<std::uint64_t>(t));
    m.uint<std::uint64_t>(static_cast<std::uint64_t>(t));
    m.raw(cdr);
    record(chunk_, 0x05, m);
    if (chunk_start_ < 0) chunk_start_ = t;
    chunk_end_ = t;
    ++counts_[id];
    if (chunk_.size() > o_.chunk_bytes) flush();
  }

  void close() override {
    if (closed_) return;
    closed_ = true;
    flush();
    Bytes end;
    end.uint<std::uint32_t>(0);
    record(out_, 0x0F, end);  // DataEnd
    std::uint64_t summary_start = 0;
    if (o_.summary) {
      summary_start = written_ + out_.size();
      for (const Bytes& s : schema_records_) record(out_, 0x03, s);
      for (const Bytes& c : channel_records_) record(out_, 0x04, c);
      Bytes st;
      std::uint64_t total = 0;
      for (const auto& [id, n] : counts_) total += n;
      st.uint<std::uint64_t>(total);
      st.uint<std::uint16_t>(static_cast<std::uint16_t>(schema_records_.size()));
      st.uint<std::uint32_t>(static_cast<std::uint32_t>(channel_records_.size()));
      st.uint<std::uint32_t>(0);
      st.uint<std::uint32_t>(0);
      st.uint<std::uint32_t>(chunks_);
      st.uint<std::uint64_t>(0);
      st.uint<std::uint64_t>(0);
      st.uint<std::uint32_t>(static_cast<std::uint32_t>(counts_.size() * 10));
      for (const auto& [id, n] : counts_) {
        st.uint<std::uint16_t>(id);
        st.uint<std::uint64_t>(n);
      }
      record(out_, 0x0B, st);
    }
    Bytes f;
    f.uint<std::uint64_t>(summary_start);
    f.uint<std::uint64_t>(0);
    f.uint<std::uint32_t>(0);
    record(out_, 0x02, f);
    out_.insert(out_.end(), kMagic, kMagic + 8);
    spill();
    file_.close();
  }

 private:
  void flush() {
    if (chunk_.empty()) return;
    std::vector<std::uint8_t> packed;
    if (o_.compression == "zstd") {
      packed.resize(ZSTD_compressBound(chunk_.size()));
      packed.resize(ZSTD_compress(packed.data(), packed.size(), chunk_.data(), chunk_.size(), 3));
    } else if (o_.compression == "lz4") {
      packed.resize(LZ4F_compressFrameBound(chunk_.size(), nullptr));
      packed.resize(LZ4F_compressFrame(packed.data(), packed.size(), chunk_.data(), chunk_.size(), nullptr));
    } else {
      packed = chunk_;
    }
    Bytes c;
    c.uint<std::uint64_t>(static_cast<std::uint64_t>(chunk_start_));
    c.uint<std::uint64_t>(static_cast<std::uint64_t>(chunk_end_));
    c.uint<std::uint64_t>(chunk_.size());
    c.uint<std::uint32_t>(o_.crc ? crc32_of(chunk_) : 0);
    c.string(o_.compression);
    c.uint<std::uint64_t>(packed.size());
    c.raw(packed);
    record(out_, 0x06, c);
    spill();
    ++chunks_;
    chunk_.clear();
    chunk_start_ = -1;
  }

  /// Writes what is buffered, so a long file is never held in memory.
  void spill() {
    file_.write(reinterpret_cast<const char*>(out_.data()), static_cast<std::streamsize>(out_.size()));
    written_ += out_.size();
    out_.clear();
  }

  McapOptions o_;
  std::ofstream file_;
  std::uint64_t written_ = 0;
  std::vector<std::uint8_t> out_;
  std::vector<std::uint8_t> chunk_;
  Timestamp chunk_start_ = -1, chunk_end_ = 0;
  std::map<std::string, std::uint16_t> channels_;
  std::map<std::uint16_t, std::uint64_t> counts_;
  std::vector<Bytes> schema_records_, channel_records_;
  std::uint32_t sequence_ = 0;
  std::uint32_t chunks_ = 0;
  bool closed_ = false;
};

}  // namespace

std::unique_ptr<Ros2BagWriter> make_db3_writer(const std::string& file) { return std::make_unique<Db3Writer>(file); }

std::unique_ptr<Ros2BagWriter> make_mcap_writer(const std::string& file, const McapOptions& options) {
  return std::make_unique<McapWriter>(file, options);
}

void write_metadata_yaml(const std::string& dir, const std::string& storage, const std::vector<std::string>& files) {
  std::ofstream y(dir + "/metadata.yaml");
  y << "rosbag2_bagfile_information:\n  version: 9\n  storage_identifier: " << storage
    << "\n  relative_file_paths:\n";
  for (const auto& f : files) y << "    - " << f << "\n";
  y << "  duration:\n    nanoseconds: 0\n  message_count: 0\n  topics_with_message_count: []\n";
}

Eigen::Vector3d synthetic_accel_at(Timestamp t) {
  const double s = ns_to_seconds(t - 1'000 * kNanosPerSecond);
  return {0.1 + 0.2 * s, -9.8 + 0.05 * s, 0.3 - 0.1 * s};
}

namespace {

cv::Mat color_rgb(const SyntheticRos2Spec& spec, int i) {
  cv::Mat m(spec.height, spec.width, CV_8UC3);
  for (int y = 0; y < spec.height; ++y)
    for (int x = 0; x < spec.width; ++x) {
      const auto c = synthetic_rgb(i, x, y);
      m.at<cv::Vec3b>(y, x) = {c[0], c[1], c[2]};
    }
  return m;
}

cv::Mat depth_mm(const SyntheticRos2Spec& spec, int i) {
  cv::Mat m(spec.height, spec.width, CV_16UC1);
  for (int y = 0; y < spec.height; ++y)
    for (int x = 0; x < spec.width; ++x) m.at<std::uint16_t>(y, x) = synthetic_depth_mm(i, x, y);
  return m;
}

std::vector<std::uint8_t> color_message(const SyntheticRos2Spec& spec, int i, Timestamp t) {
  const cv::Mat rgb = color_rgb(spec, i);
  if (spec.color == "rgb8") return cdr_image(t, rgb, "rgb8");
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  if (spec.color == "bgr8") return cdr_image(t, bgr, "bgr8");
  std::vector<std::uint8_t> png;
  cv::imencode(".png", bgr, png);
  return cdr_compressed_image(t, "rgb8; png compressed bgr8", png);
}

std::vector<std::uint8_t> depth_message(const SyntheticRos2Spec& spec, int i, Timestamp t) {
  const cv::Mat mm = depth_mm(spec, i);
  if (spec.depth == "16UC1") return cdr_image(t, mm, "16UC1");
  if (spec.depth == "32FC1") {
    cv::Mat m(mm.rows, mm.cols, CV_32FC1);
    for (int y = 0; y < mm.rows; ++y)
      for (int x = 0; x < mm.cols; ++x) m.at<float>(y, x) = static_cast<float>(mm.at<std::uint16_t>(y, x) / 1000.0);
    return cdr_image(t, m, "32FC1");
  }
  std::vector<std::uint8_t> png;
  cv::imencode(".png", mm, png);
  return cdr_compressed_image(t, "16UC1; png compressed", png);
}

}  // namespace

void write_synthetic_ros2(Ros2BagWriter& w, const SyntheticRos2Spec& spec) {
  const bool compressed_color = spec.color == "png", compressed_depth = spec.depth == "png";
  w.add_topic("/cam0/color", compressed_color ? "sensor_msgs/msg/CompressedImage" : "sensor_msgs/msg/Image");
  w.add_topic("/cam0/depth", compressed_depth ? "sensor_msgs/msg/CompressedImage" : "sensor_msgs/msg/Image");
  w.add_topic("/imu", "sensor_msgs/msg/Imu");
  if (spec.separate_accel) w.add_topic("/accel", "sensor_msgs/msg/Imu");
  if (spec.camera_info) {
    w.add_topic("/cam0/camera_info", "sensor_msgs/msg/CameraInfo");
    w.write("/cam0/camera_info", spec.t0, cdr_camera_info(spec.t0, spec.width, spec.height, "plumb_bob",
                                                         {0.01, -0.002, 0.0, 0.0, 0.0}, 7.5, 7.25, 3.5, 2.5));
  }
  const Timestamp end = spec.t0 + (spec.frames - 1) * spec.frame_period;
  Timestamp ti = spec.t0, ta = spec.t0;
  int j = 0;
  for (int i = 0; i < spec.frames; ++i) {
    const Timestamp tc = spec.t0 + i * spec.frame_period;
    for (; ti <= tc && ti <= end; ti += spec.imu_period, ++j) {
      if (spec.separate_accel) {
        for (; ta <= ti; ta += spec.accel_period)
          w.write("/accel", ta, cdr_imu(ta, Eigen::Vector3d::Zero(), synthetic_accel_at(ta)));
        w.write("/imu", ti, cdr_imu(ti, synthetic_gyro(j), Eigen::Vector3d::Zero()));
      } else {
        w.write("/imu", ti, cdr_imu(ti, synthetic_gyro(j), synthetic_accel_at(ti)));
      }
    }
    w.write("/cam0/color", tc, color_message(spec, i, tc));
    w.write("/cam0/depth", tc, depth_message(spec, i, tc));
  }
  if (spec.separate_accel)  // one accelerometer sample after the last gyroscope sample
    w.write("/accel", ta, cdr_imu(ta, Eigen::Vector3d::Zero(), synthetic_accel_at(ta)));
  w.close();
}

}  // namespace pgdvio::testing
