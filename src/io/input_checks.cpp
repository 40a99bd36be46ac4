#include "pgdvio/io/input_checks.hpp"

#include <algorithm>
#include <cmath>

#include "pgdvio/core/error.hpp"

namespace pgdvio {

CheckedSource::CheckedSource(std::unique_ptr<DatasetSource> inner, std::string name, InputCheckOptions options)
    : inner_(std::move(inner)), name_(std::move(name)), options_(options) {
  report_.imu_rate_configured = inner_->calibration().imu.rate_hz;
}

std::optional<SensorEvent> CheckedSource::next() {
  for (;;) {
    std::optional<SensorEvent> ev = inner_->next();
    if (!ev) {
      if (report_.frames == 0) throw InputError(name_, 0, "the dataset holds no RGB-D frame");
      if (report_.frames == 1) throw InputError(name_, 0, "the dataset holds a single frame: odometry needs two or more");
      return ev;
    }
    if (const auto* s = std::get_if<ImuSample>(&*ev)) {
      if (!keep_imu(*s)) continue;
      ++report_.imu_samples;
      return ev;
    }
    const RgbdFrame& f = std::get<RgbdFrame>(*ev);
    if (last_frame_ && f.t <= *last_frame_) {
      throw InputError(name_, 0, "frame " + f.source + ": its stamp " + seconds_text(f.t) +
                                     (f.t == *last_frame_ ? " repeats the previous frame's"
                                                          : " is earlier than the previous frame's"));
    }
    last_frame_ = f.t;
    ++report_.frames;
    return ev;
  }
}

bool CheckedSource::keep_imu(const ImuSample& s) {
  if (!s.gyro.allFinite() || !s.accel.allFinite()) {
    ++report_.warnings["imu_sample_not_finite"];
    return false;
  }
  if (s.gyro.cwiseAbs().maxCoeff() > options_.max_gyro || s.accel.cwiseAbs().maxCoeff() > options_.max_accel) {
    ++report_.warnings["imu_sample_implausible"];
    return false;
  }
  if (last_imu_ && s.t == *last_imu_) {
    ++report_.warnings["imu_stamp_repeated"];
    return false;
  }
  if (last_imu_ && s.t < *last_imu_) {
    throw InputError(name_, 0, "IMU stamp " + seconds_text(s.t) + " is earlier than the previous sample's " +
                                   seconds_text(*last_imu_));
  }
  measure_rate(s.t);
  last_imu_ = s.t;
  return true;
}

// The median interval: robust to the odd dropped sample or burst. A rate far from the configured
// one is worth a warning, not an error: propagation integrates the real intervals; only the
// per-sample noise assumed from rate_hz is then off.
void CheckedSource::measure_rate(Timestamp t) {
  if (rate_done_ || !last_imu_) return;
  intervals_.push_back(t - *last_imu_);
  if (static_cast<int>(intervals_.size()) < options_.rate_intervals) return;
  rate_done_ = true;
  std::nth_element(intervals_.begin(), intervals_.begin() + intervals_.size() / 2, intervals_.end());
  const Timestamp median = intervals_[intervals_.size() / 2];
  report_.imu_rate_measured = 1.0 / ns_to_seconds(median);
  const double ratio = report_.imu_rate_measured / report_.imu_rate_configured;
  if (ratio > options_.rate_tolerance || ratio < 1.0 / options_.rate_tolerance) ++report_.warnings["imu_rate_mismatch"];
  intervals_.clear();
  intervals_.shrink_to_fit();
}

}  // namespace pgdvio
