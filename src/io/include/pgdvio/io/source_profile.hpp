#pragma once
// Where the input side of a run spends its time: wall and thread-CPU time of producing IMU
// samples and frames (reading, decoding), and how long the consumer (the estimator's thread)
// waited in next(). `pgdvio run --profile` prints these beside the estimator's stage times.
#include <memory>

#include "pgdvio/core/dataset_source.hpp"

namespace pgdvio {

/// Accumulated time of one stage.
struct StageTime {
  double wall_ms = 0.0;  ///< wall clock, ms
  double cpu_ms = 0.0;   ///< CPU time of the thread that did the work, ms
  long count = 0;        ///< how many times the stage ran

  void add(double wall, double cpu) {
    wall_ms += wall;
    cpu_ms += cpu;
    ++count;
  }
};

/// The input side's time over a whole run.
struct SourceProfile {
  StageTime imu;     ///< next() calls of the dataset reader that gave an IMU sample
  StageTime frames;  ///< next() calls of the dataset reader that gave a frame (read + decode)
  StageTime prepare; ///< work on the decoded frames ahead of the estimator (reader thread only)
  long frames_unprepared = 0;  ///< frames handed over without that work (PrefetchOptions::share_preparation)
  /// Time the consumer spent in next(): with a reader thread the time it waited for the queue,
  /// without one the reading and decoding itself.
  StageTime wait;
  long queue_max_frames = 0;    ///< most decoded frames held ahead at once (reader thread)
  double queue_max_mb = 0.0;    ///< most MB of decoded images held ahead at once (reader thread)
};

/// Thread CPU time of the calling thread, ms (CLOCK_THREAD_CPUTIME_ID).
double source_thread_cpu_ms();
/// A monotonic wall clock, ms.
double source_wall_ms();

/// Bytes of image data an event holds (0 for an IMU sample).
std::size_t event_image_bytes(const SensorEvent& e);

/// Wraps a source on the calling thread and times each next() (no reader thread).
class TimedSource final : public DatasetSource {
 public:
  explicit TimedSource(std::unique_ptr<DatasetSource> inner) : inner_(std::move(inner)) {}
  const SensorCalibration& calibration() const override { return inner_->calibration(); }
  std::optional<SensorEvent> next() override;
  long frame_count() const override { return inner_->frame_count(); }
  const SourceProfile& profile() const { return profile_; }
  DatasetSource& inner() { return *inner_; }

 private:
  std::unique_ptr<DatasetSource> inner_;
  SourceProfile profile_;
};

}  // namespace pgdvio
