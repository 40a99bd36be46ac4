// Opening and running a recording: the file side in front of the streaming Odometry.
#include "pgdvio/recording.hpp"

#include <chrono>

#include "pgdvio/io/config.hpp"
#include "pgdvio/run_summary.hpp"

namespace pgdvio {

Recording open_recording(const std::string& path, const std::string& config_file, const std::string& mode) {
  const Config config = config_file.empty() ? Config{} : load_config(config_file);
  Recording r;
  r.path = path;
  load_estimator_options(config, r.options);
  if (!mode.empty()) r.options.mode = mode;
  validate_estimator_options(r.options);
  r.kind = detect_dataset(path, config.dataset.format);
  r.ground_truth_frame = r.kind == DatasetKind::kBag ? PoseFrame::kImu : PoseFrame::kCamera;
  r.ground_truth = find_groundtruth(path);
  r.source = open_dataset(path, config);
  return r;
}

RecordingRun run_recording(Recording& recording, Logger* logger) {
  RecordingRun run;
  run.frame = recording.ground_truth_frame;
  Odometry odo(recording.source->calibration(), recording.options, 1000.0, logger);
  const auto wall0 = std::chrono::steady_clock::now();
  Timestamp first_t = -1, last_t = 0;
  while (auto event = recording.source->next()) {
    if (const auto* f = std::get_if<RgbdFrame>(&*event)) {
      if (first_t < 0) first_t = f->t;
      last_t = f->t;
    }
    for (const PoseEstimate& p : odo.add(*event)) run.poses.push_back(pose_row(p, run.frame));
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  run.initialized = odo.initialized();
  run.init_status = odo.init_status();
  run.stats = odo.stats();
  run.health = odo.health();
  run.planes = odo.plane_map();
  run.summary = run_summary(odo, {recording.path, dataset_kind_name(recording.kind), run.frame == PoseFrame::kImu,
                                  static_cast<long>(run.poses.size()),
                                  first_t < 0 ? 0.0 : ns_to_seconds(last_t - first_t), wall, nullptr});
  return run;
}

}  // namespace pgdvio
