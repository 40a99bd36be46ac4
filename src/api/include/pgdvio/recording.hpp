#pragma once
// Recordings on disk, for programs that want pgdvio to read them: open a dataset (CID-SIMS or
// TUM folder, ROS1 bag, simulator output) with its config file, or run one through Odometry
// start to end. This is the file side; pgdvio/odometry.hpp is the I/O-free core it feeds.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pgdvio/core/dataset_source.hpp"
#include "pgdvio/io/dataset.hpp"
#include "pgdvio/odometry.hpp"

namespace pgdvio {

/// An opened dataset: its event stream and calibration, the estimator options of its config.
struct Recording {
  std::string path;  ///< the dataset as opened
  std::unique_ptr<DatasetSource> source;
  DatasetKind kind = DatasetKind::kCidSims;
  /// The config's `estimator:` section, `mode` applied, checked (validate_estimator_options).
  EstimatorOptions options;
  /// The frame of the dataset's ground truth, and so of the poses `pgdvio run` writes: the IMU
  /// for bags (VCU-RVI), the camera for folders.
  PoseFrame ground_truth_frame = PoseFrame::kCamera;
  /// The folder's ground-truth file, if it has one.
  std::optional<std::string> ground_truth;
};

/// Opens `path` as `pgdvio run --dataset path --config config_file --mode mode` does ("" = none /
/// the config's). Throws InputError for a missing or bad file.
Recording open_recording(const std::string& path, const std::string& config_file = "",
                         const std::string& mode = "");

/// What running a whole recording gave.
struct RecordingRun {
  std::vector<PoseRow> poses;  ///< in ground_truth_frame, one per processed frame
  PoseFrame frame = PoseFrame::kCamera;
  bool initialized = false;
  std::string init_status;     ///< why the filter never started ("" when it did)
  EstimatorStats stats;
  HealthStats health;
  std::vector<MapPlane> planes;
  /// summary.json as `pgdvio run` writes it (pgdvio/run_summary.hpp), without `input`: the
  /// stream is not passed through the command line's input checks.
  nlohmann::json summary;
};

/// Streams the recording through an Odometry, event by event, keeping only the poses.
RecordingRun run_recording(Recording& recording, Logger* logger = nullptr);

}  // namespace pgdvio
