// The container-independent half of the ROS recording readers: per-topic streams, color-depth
// pairing, the gyroscope-accelerometer merge and the time-ordered hand-out.
#include "rgbd_imu_stream.hpp"

#include <cstdlib>
#include <deque>
#include <opencv2/core.hpp>

#include "pgdvio/core/error.hpp"

namespace pgdvio::ros_common {
namespace {

/// One topic in record order, holding at most the next two messages (pairing and the IMU merge
/// look one ahead).
template <class T>
class TopicStream {
 public:
  TopicStream(const std::string& file, TopicInput<T> input, long* zero_stamps)
      : file_(file), input_(std::move(input)), zero_stamps_(zero_stamps) {}
  TopicStream(const TopicStream&) = delete;
  TopicStream& operator=(const TopicStream&) = delete;

  bool empty() { return !fill(1); }
  const T& front() { fill(1); return held_.front(); }
  const T* second() { return fill(2) ? &held_[1] : nullptr; }
  void pop() { held_.pop_front(); ++consumed_; }
  long total() const { return input_.total; }
  /// Messages not yet consumed; 0 when the container did not say how many it holds.
  long remaining() const { return input_.total < 0 ? 0 : input_.total - consumed_; }
  const std::string& topic() const { return input_.topic; }
  MessageRef ref(long index) const { return MessageRef{file_, input_.topic, index}; }

 private:
  bool fill(std::size_t n) {
    while (held_.size() < n && !ended_) {
      std::optional<T> item = read_next();
      if (!item) ended_ = true;
      else held_.push_back(std::move(*item));
    }
    return held_.size() >= n;
  }

  std::optional<T> read_next() {
    const MessageRef r = ref(read_);
    std::optional<T> item;
    try {
      item = input_.read(r);
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      r.fail("cannot read the message (corrupt file?): " + one_line(e.what()));
    }
    if (!item) return item;
    item->index = read_;
    if (item->t == 0) {  // unset header stamp: the recorder's receive time is all there is
      item->t = item->receive_t;
      ++*zero_stamps_;
    }
    if (read_ > 0 && item->t <= last_t_)
      r.fail("stamp " + seconds_text(item->t) + " s is not after the previous message's " +
             seconds_text(last_t_) + " s");
    last_t_ = item->t;
    ++read_;
    return item;
  }

  const std::string& file_;
  TopicInput<T> input_;
  long* zero_stamps_;
  std::deque<T> held_;
  bool ended_ = false;
  long consumed_ = 0;
  long read_ = 0;
  Timestamp last_t_ = 0;
};

using ImageStream = TopicStream<ImageMessage>;
using ImuStream = TopicStream<ImuMessage>;

/// IMU samples from one topic, or from a gyroscope and an accelerometer topic merged onto the
/// gyroscope's stamps (see RgbdImuStream).
class ImuFeed {
 public:
  ImuFeed(std::unique_ptr<ImuStream> imu, std::unique_ptr<ImuStream> accel, double accel_scale,
          BagStats* stats)
      : imu_(std::move(imu)), accel_(std::move(accel)), accel_scale_(accel_scale), stats_(stats) {}

  bool empty() { return !fill(); }
  Timestamp front_t() { fill(); return next_->t; }
  ImuSample pop() {
    fill();
    ImuSample s = *next_;
    next_.reset();
    return s;
  }

 private:
  bool fill() {
    if (next_) return true;
    if (!accel_) {
      if (imu_->empty()) return false;
      const ImuMessage& m = imu_->front();
      next_ = ImuSample{m.t, m.gyro, accel_scale_ * m.accel};
      imu_->pop();
      return true;
    }
    while (!imu_->empty()) {
      const ImuMessage g = imu_->front();
      imu_->pop();
      if (auto a = accel_at(g.t)) {
        next_ = ImuSample{g.t, g.gyro, accel_scale_ * *a};
        return true;
      }
      ++stats_->imu_unmerged;
    }
    return false;
  }

  /// The accelerometer at time t, linear between the samples around it; nullopt outside them.
  std::optional<Eigen::Vector3d> accel_at(Timestamp t) {
    if (accel_->empty()) return std::nullopt;
    while (const ImuMessage* a1 = accel_->second()) {
      if (a1->t > t) break;
      accel_->pop();
    }
    const ImuMessage& a0 = accel_->front();
    if (a0.t == t) return a0.accel;
    const ImuMessage* a1 = accel_->second();
    if (a0.t > t || !a1) return std::nullopt;
    const double w = static_cast<double>(t - a0.t) / static_cast<double>(a1->t - a0.t);
    return (1.0 - w) * a0.accel + w * a1->accel;
  }

  std::unique_ptr<ImuStream> imu_;
  std::unique_ptr<ImuStream> accel_;  ///< null: acceleration comes with imu_
  double accel_scale_;
  BagStats* stats_;
  std::optional<ImuSample> next_;
};

}  // namespace

struct RgbdImuStream::Impl {
  std::string path;
  StreamSettings settings;
  SensorCalibration calib;
  BagStats stats;
  std::unique_ptr<ImageStream> color;
  std::unique_ptr<ImageStream> depth;
  std::unique_ptr<ImuFeed> imu;  ///< null when the recording is read without IMU
  bool frame_ready = false;      ///< color->front() and depth->front() are a pair
  bool tails_counted = false;

  bool find_pair();
  RgbdFrame decode_frame();
  void check_size(const RgbdFrame& frame, long color_index, long depth_index) const;
};

RgbdImuStream::RgbdImuStream(std::string path, StreamInputs inputs, StreamSettings settings,
                             const SensorCalibration& calib)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.path = std::move(path);
  s.settings = std::move(settings);
  s.calib = calib;
  const auto no_messages = [&](const std::string& topic) {
    throw InputError(s.path, 0, "topic " + topic + " has no messages");
  };
  s.color = std::make_unique<ImageStream>(s.path, std::move(inputs.color), &s.stats.zero_stamps);
  s.depth = std::make_unique<ImageStream>(s.path, std::move(inputs.depth), &s.stats.zero_stamps);
  // Read the first message of each topic now, so a wrong encoding is reported before any output.
  if (s.color->empty()) no_messages(s.color->topic());
  if (s.depth->empty()) no_messages(s.depth->topic());
  if (inputs.imu) {
    auto imu = std::make_unique<ImuStream>(s.path, std::move(*inputs.imu), &s.stats.zero_stamps);
    if (imu->empty()) no_messages(imu->topic());
    std::unique_ptr<ImuStream> accel;
    if (inputs.accel) {
      accel = std::make_unique<ImuStream>(s.path, std::move(*inputs.accel), &s.stats.zero_stamps);
      if (accel->empty()) no_messages(accel->topic());
    }
    s.imu = std::make_unique<ImuFeed>(std::move(imu), std::move(accel), s.settings.accel_scale, &s.stats);
  }
}

RgbdImuStream::~RgbdImuStream() = default;

/// Advances color and depth to the next pair within max_pair_dt, dropping images without a
/// partner; a later image that is closer to the candidate partner wins the pair.
bool RgbdImuStream::Impl::find_pair() {
  const Timestamp tolerance = seconds_to_ns(settings.max_pair_dt);
  while (!color->empty() && !depth->empty()) {
    const Timestamp c = color->front().t;
    const Timestamp d = depth->front().t;
    const Timestamp gap = std::llabs(c - d);
    if (gap <= tolerance) {
      if (const ImageMessage* d1 = depth->second(); d1 && std::llabs(c - d1->t) < gap) {
        depth->pop();
        ++stats.unpaired_depth;
        continue;
      }
      if (const ImageMessage* c1 = color->second(); c1 && std::llabs(c1->t - d) < gap) {
        color->pop();
        ++stats.unpaired_color;
        continue;
      }
      return true;
    }
    if (c < d) {
      color->pop();
      ++stats.unpaired_color;
    } else {
      depth->pop();
      ++stats.unpaired_depth;
    }
  }
  if (!tails_counted) {  // one topic ended: what is left of the other has no partner
    stats.unpaired_color += color->remaining();
    stats.unpaired_depth += depth->remaining();
    tails_counted = true;
  }
  return false;
}

void RgbdImuStream::Impl::check_size(const RgbdFrame& frame, long color_index, long depth_index) const {
  const MessageRef ref = color->ref(color_index);
  const auto size_text = [](const cv::Mat& m) {
    return std::to_string(m.cols) + "x" + std::to_string(m.rows);
  };
  if (frame.color.size() != frame.depth.size())
    ref.fail("color image " + size_text(frame.color) + " and depth image " + size_text(frame.depth) +
             " (" + depth->topic() + " message " + std::to_string(depth_index) +
             ") differ in size; depth must be registered to color");
  const CameraModel& cam = calib.camera;
  if (cam.fx > 0.0 && (frame.color.cols != cam.width || frame.color.rows != cam.height))
    ref.fail("image " + size_text(frame.color) + " does not match the calibration's " +
             std::to_string(cam.width) + "x" + std::to_string(cam.height));
}

RgbdFrame RgbdImuStream::Impl::decode_frame() {
  const ImageMessage& c = color->front();
  const ImageMessage& d = depth->front();
  const long color_index = c.index;
  const long depth_index = d.index;
  const MessageRef cref = color->ref(color_index);
  const MessageRef dref = depth->ref(depth_index);
  RgbdFrame frame;
  frame.t = c.t;
  frame.t_depth = d.t;
  try {  // OpenCV may throw on malformed compressed images instead of returning an empty one
    frame.color = c.compressed ? decode_color(c.jpeg_png, cref) : decode_color(c.raw, cref);
  } catch (const cv::Exception& e) {
    cref.fail("cannot decode the image: " + one_line(e.what()));
  }
  const double units = settings.depth_units_per_metre;
  try {
    frame.depth = d.compressed ? decode_depth(d.jpeg_png, units, dref) : decode_depth(d.raw, units, dref);
  } catch (const cv::Exception& e) {
    dref.fail("cannot decode the depth image: " + one_line(e.what()));
  }
  if (const auto& reg = settings.registration) {
    const CameraModel& dc = reg->depth_camera();
    if (frame.depth.cols != dc.width || frame.depth.rows != dc.height)
      dref.fail("depth image " + std::to_string(frame.depth.cols) + "x" + std::to_string(frame.depth.rows) +
                " does not match its camera_info's " + std::to_string(dc.width) + "x" +
                std::to_string(dc.height));
    frame.depth = reg->apply(frame.depth);
  }
  check_size(frame, color_index, depth_index);
  frame.source = path + " " + color->topic() + " #" + std::to_string(color_index);
  return frame;
}

long RgbdImuStream::frame_count() const {
  const long c = impl_->color->total(), d = impl_->depth->total();
  return c < 0 || d < 0 ? -1 : std::min(c, d);
}

const BagStats& RgbdImuStream::stats() const { return impl_->stats; }

std::optional<SensorEvent> RgbdImuStream::next() {
  Impl& s = *impl_;
  if (!s.frame_ready) s.frame_ready = s.find_pair();
  const bool have_imu = s.imu && !s.imu->empty();
  if (!s.frame_ready && !have_imu) return std::nullopt;
  // One clock for both: t_imu = t_cam + time_offset; IMU first on a tie, so propagation reaches
  // the frame's time before the frame is processed.
  if (have_imu && (!s.frame_ready || s.imu->front_t() <= s.color->front().t + s.calib.time_offset)) {
    ++s.stats.imu_samples;
    return s.imu->pop();
  }
  RgbdFrame frame = s.decode_frame();
  s.color->pop();
  s.depth->pop();
  s.frame_ready = false;
  ++s.stats.frames;
  return frame;
}

}  // namespace pgdvio::ros_common
