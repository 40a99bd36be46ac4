#pragma once
// timings.txt: one row per processed frame of a run, with the wall time of each pipeline stage and
// how many points and planes the filter tracked. `pgdvio run` writes it (summary.json keeps only
// the statistics); the report plots it. Whitespace-separated like the other text files of a run,
// with a `#` header naming the columns (docs/report.md).
#include <cstdio>
#include <filesystem>
#include <vector>

#include "pgdvio/core/time.hpp"

namespace pgdvio {

/// One processed frame. Times are wall-clock ms of the stages of Estimator::process_frame.
struct FrameLogRecord {
  Timestamp t = 0;               ///< frame time, camera clock (trajectory.tum's stamp with --output-clock camera), ns
  double total_ms = 0.0;         ///< the whole frame
  double cpu_total_ms = 0.0;     ///< thread CPU time of the whole frame
  double tracking_ms = 0.0;      ///< point front end (pyramid, KLT, RANSAC, detection, depth)
  double propagation_ms = 0.0;   ///< IMU propagation and cloning
  double update_ms = 0.0;        ///< MSCKF and SLAM point updates
  double planes_ms = 0.0;        ///< plane extraction and plane updates (planes, full)
  double drift_ms = 0.0;         ///< drift detection and de-drift update (full)
  double marginalization_ms = 0.0;  ///< marginalizing the oldest clone
  long tracked_points = 0;       ///< point observations of the frame(s) since the previous row
  long slam_points = 0;          ///< SLAM points in the state after the frame
  long planes_in_state = 0;      ///< plane landmarks in the state after the frame
};

/// Streams timings.txt row by row; memory does not grow with the run.
class FrameLogWriter {
 public:
  /// Creates the file and writes the header. Throws InputError when it cannot be created.
  explicit FrameLogWriter(const std::filesystem::path& file);
  FrameLogWriter(const FrameLogWriter&) = delete;
  FrameLogWriter& operator=(const FrameLogWriter&) = delete;
  ~FrameLogWriter();

  void write(const FrameLogRecord& r);
  /// Closes the file; throws InputError if any write failed.
  void finish();

 private:
  std::filesystem::path file_;
  std::FILE* f_ = nullptr;
  bool ok_ = true;
};

/// Reads timings.txt. Throws InputError (file:line) on a missing file, a row without the header's
/// column count or a stamp that does not increase.
std::vector<FrameLogRecord> read_frame_log(const std::filesystem::path& file);

}  // namespace pgdvio
