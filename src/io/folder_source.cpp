#include "pgdvio/io/folder_source.hpp"

#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <vector>
#include <opencv2/imgproc.hpp>

#include "pgdvio/core/error.hpp"
#include "pgdvio/png/png_decoder.hpp"

namespace fs = std::filesystem;

namespace pgdvio {
namespace {

std::string describe_type(const cv::Mat& m) {
  const int depth = m.depth();
  const char* bits = depth == CV_8U    ? "8-bit"
                     : depth == CV_16U ? "16-bit"
                     : depth == CV_32F ? "32-bit float"
                                       : "non-8/16-bit";
  return std::string(bits) + " " + std::to_string(m.channels()) + "-channel";
}

std::string resolve(const std::string& root, const std::string& listed,
                    const std::string& fallback_dir) {
  const fs::path direct = fs::path(listed).is_absolute() ? fs::path(listed) : fs::path(root) / listed;
  std::error_code ec;
  if (fs::exists(direct, ec) || fallback_dir.empty()) return direct.string();
  const fs::path alt = fs::path(root) / fallback_dir / fs::path(listed).filename();
  return fs::exists(alt, ec) ? alt.string() : direct.string();
}

// A PNG ends with its IEND chunk. One cut short (a copy interrupted, a full disk) is told here,
// because libpng would print its own "libpng error" line beside ours.
bool png_truncated(const std::vector<uchar>& bytes) {
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  static const unsigned char kIend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
  if (bytes.size() < 8 || std::memcmp(bytes.data(), kSignature, 8) != 0) return false;
  return bytes.size() < 20 || std::memcmp(bytes.data() + bytes.size() - 12, kIend, 12) != 0;
}

/// The image as cv::imdecode(bytes, IMREAD_UNCHANGED) gives it: PNGs of the formats datasets use
/// by pgdvio's own decoder (about half the cost, png_decoder.hpp), anything else by OpenCV. A PNG
/// the decoder finds damaged goes to OpenCV too, which accepts some damage; if OpenCV refuses it
/// as well, `damage` says what the decoder found. Empty if the bytes do not decode.
cv::Mat decode_image(const std::vector<uchar>& bytes, std::string& damage) {
  if (bytes.empty()) return {};
  png::DecodeResult r = png::decode(bytes.data(), bytes.size());
  if (r.status == png::DecodeStatus::kDecoded) return r.image;
  if (r.status == png::DecodeStatus::kCorrupt) damage = r.reason;
  try {
    return cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    return {};
  }
}

/// The file's bytes (timed as reading), then the image decoded from them (timed as decoding).
cv::Mat read_image(const std::string& file, const FrameRecord& rec, const char* what, DecodeTimes* times) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    throw InputError(rec.list_file, rec.line, std::string(what) + " image " + file + ": no such file");
  }
  double w0 = source_wall_ms(), c0 = source_thread_cpu_ms();
  std::vector<uchar> bytes;
  {
    std::ifstream in(file, std::ios::binary);
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    if (in && size > 0) {
      bytes.resize(static_cast<std::size_t>(size));
      in.seekg(0);
      in.read(reinterpret_cast<char*>(bytes.data()), size);
    }
    if (!in) bytes.clear();
  }
  if (times) times->read.add(source_wall_ms() - w0, source_thread_cpu_ms() - c0);
  w0 = source_wall_ms();
  c0 = source_thread_cpu_ms();
  if (png_truncated(bytes)) {
    throw InputError(rec.list_file, rec.line, std::string(what) + " image " + file + ": cannot decode (truncated PNG)");
  }
  std::string damage;
  cv::Mat m = decode_image(bytes, damage);
  if (times) times->decode.add(source_wall_ms() - w0, source_thread_cpu_ms() - c0);
  if (m.empty()) {
    throw InputError(rec.list_file, rec.line, std::string(what) + " image " + file + ": cannot decode" +
                                                  (damage.empty() ? "" : " (" + damage + ")"));
  }
  return m;
}

cv::Mat to_color(cv::Mat m, const std::string& file, const FrameRecord& rec) {
  if (m.depth() != CV_8U) {
    throw InputError(rec.list_file, rec.line, "colour image " + file + " is " + describe_type(m) +
                                                   ", expected 8-bit");
  }
  if (m.channels() == 4) cv::cvtColor(m, m, cv::COLOR_BGRA2BGR);
  if (m.channels() != 1 && m.channels() != 3) {
    throw InputError(rec.list_file, rec.line, "colour image " + file + " is " + describe_type(m));
  }
  return m;
}

cv::Mat to_depth_metres(const cv::Mat& raw, double scale, const std::string& file,
                        const FrameRecord& rec) {
  if (raw.type() != CV_16UC1) {
    throw InputError(rec.list_file, rec.line, "depth image " + file + " is " +
                                                   describe_type(raw) +
                                                   ", expected 16-bit single-channel");
  }
  cv::Mat metres;
  raw.convertTo(metres, CV_32FC1, 1.0 / scale);  // 0 (no measurement) stays 0
  return metres;
}

}  // namespace

RgbdFrame decode_frame(const FrameRecord& rec, const FrameDecoding& how, const CameraModel& cam,
                       DecodeTimes* times) {
  const std::string color_file = resolve(how.root, rec.color, how.color_fallback_dir);
  const std::string depth_file = resolve(how.root, rec.depth, how.depth_fallback_dir);
  RgbdFrame f;
  f.t = rec.t;
  f.t_depth = rec.t_depth;
  f.source = color_file;
  const cv::Mat color = read_image(color_file, rec, "colour", times);
  double w0 = source_wall_ms(), c0 = source_thread_cpu_ms();
  f.color = to_color(color, color_file, rec);
  if (times) times->decode.add(source_wall_ms() - w0, source_thread_cpu_ms() - c0);
  const cv::Mat raw_depth = read_image(depth_file, rec, "depth", times);
  w0 = source_wall_ms();
  c0 = source_thread_cpu_ms();
  f.depth = to_depth_metres(raw_depth, how.depth_scale, depth_file, rec);
  if (times) times->decode.add(source_wall_ms() - w0, source_thread_cpu_ms() - c0);
  if (f.color.size() != f.depth.size()) {
    throw InputError(rec.list_file, rec.line,
                     "colour " + std::to_string(f.color.cols) + "x" + std::to_string(f.color.rows) +
                         " and depth " + std::to_string(f.depth.cols) + "x" +
                         std::to_string(f.depth.rows) + " sizes differ");
  }
  if (f.color.cols != cam.width || f.color.rows != cam.height) {
    throw InputError(rec.list_file, rec.line,
                     "image " + color_file + " is " + std::to_string(f.color.cols) + "x" +
                         std::to_string(f.color.rows) + " but the calibration says " +
                         std::to_string(cam.width) + "x" + std::to_string(cam.height));
  }
  return f;
}

namespace {

// A reading, or NaN/Inf as written ("nan", "inf", "-inf"; any case): such a sample is well-formed
// text from a broken sensor, dropped and counted downstream (CheckedSource), not a file error.
std::optional<double> parse_imu_value(const std::string& text) {
  if (const std::optional<double> v = parse_double(text)) return v;
  std::string t;
  for (char c : text) t += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const bool negative = !t.empty() && t[0] == '-';
  if (!t.empty() && (t[0] == '-' || t[0] == '+')) t.erase(0, 1);
  if (t == "nan") return std::numeric_limits<double>::quiet_NaN();
  if (t == "inf" || t == "infinity") return negative ? -std::numeric_limits<double>::infinity()
                                                     : std::numeric_limits<double>::infinity();
  return std::nullopt;
}

}  // namespace

std::optional<Timestamp> ImuTextReader::peek_time() {
  const TextRow* row = rows_.peek();
  if (!row) return std::nullopt;
  return row->t;
}

ImuSample ImuTextReader::pop() {
  const TextRow row = rows_.pop();
  ImuSample s;
  s.t = row.t;
  for (int i = 0; i < 6; ++i) {
    const std::optional<double> v = parse_imu_value(row.fields[i]);
    if (!v) {
      throw InputError(rows_.path(), row.line,
                       "column " + std::to_string(i + 2) + ": bad number '" + row.fields[i] + "'");
    }
    (i < 3 ? s.gyro : s.accel)(i % 3) = *v;  // gyroscope first: t gx gy gz ax ay az
  }
  return s;
}

FolderSource::FolderSource(SensorCalibration calib, std::unique_ptr<FrameList> frames,
                           std::unique_ptr<ImuTextReader> imu, FrameDecoding decoding)
    : calib_(std::move(calib)),
      frames_(std::move(frames)),
      imu_(std::move(imu)),
      decoding_(std::move(decoding)) {
  frame_count_ = frames_->count();
}

std::optional<SensorEvent> FolderSource::next() {
  const FrameRecord* frame = frames_->peek();
  const std::optional<Timestamp> imu_t = imu_ ? imu_->peek_time() : std::nullopt;
  if (!frame && !imu_t) return std::nullopt;
  // Both stamps on the IMU clock: t_imu = t_cam + time_offset.
  if (frame && (!imu_t || frame->t + calib_.time_offset < *imu_t)) {
    const FrameRecord rec = frames_->pop();
    ++stats_.frames;
    return SensorEvent(decode_frame(rec, decoding_, calib_.camera, &times_));
  }
  ++stats_.imu_samples;
  return SensorEvent(imu_->pop());
}

FolderStats FolderSource::stats() const {
  FolderStats s = stats_;
  s.unpaired_color = frames_->unpaired();
  return s;
}

}  // namespace pgdvio
