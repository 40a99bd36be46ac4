// Opening and running a recording: the file side in front of the streaming Odometry.
#include "pgdvio/recording.hpp"

#include "pgdvio/io/config.hpp"

namespace pgdvio {

Recording open_recording(const std::string& path, const std::string& config_file, const std::string& mode) {
  const Config config = config_file.empty() ? Config{} : load_config(config_file);
  Recording r;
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
  while (auto event = recording.source->next())
    for (const PoseEstimate& p : odo.add(*event)) run.poses.push_back(pose_row(p, run.frame));
  run.initialized = odo.initialized();
  run.init_status = odo.init_status();
  run.stats = odo.stats();
  run.health = odo.health();
  run.planes = odo.plane_map();
  return run;
}

}  // namespace pgdvio
