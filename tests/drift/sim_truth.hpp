#pragma once
// What the drift diagnoses (drift_revisit_diagnosis, plane_history) share: the ground truth's
// correction of an estimate at one time, the nearest pose, the truth and options of a run over a
// simulation folder, and the command-line value reader.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "pgdvio/core/so3.hpp"
#include "pgdvio/core/time.hpp"
#include "pgdvio/estimator/estimator.hpp"
#include "pgdvio/eval/plane_map_eval.hpp"
#include "pgdvio/io/config.hpp"
#include "pgdvio/io/trajectory.hpp"

namespace pgdvio::test {

/// x_true = R x_est + t: the ground truth's correction of the estimate at one time.
struct Correction {
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();
};

/// The pose of `traj` nearest to `t` (frames are the stamps of both).
inline std::size_t nearest(const Trajectory& traj, Timestamp t) {
  const auto it = std::lower_bound(traj.stamps.begin(), traj.stamps.end(), t);
  if (it == traj.stamps.end()) return traj.size() - 1;
  const std::size_t i = it - traj.stamps.begin();
  if (i > 0 && t - traj.stamps[i - 1] < *it - t) return i - 1;
  return i;
}

/// T_gt(t) · T_est(t)⁻¹ of the camera: moves what the estimate held at `t` to the simulation's frame.
inline Correction correction_at(const Trajectory& est, const Trajectory& gt, Timestamp t) {
  const std::size_t i = nearest(est, t), j = nearest(gt, t);
  Correction c;
  c.R = gt.q_BtoW[j].toRotationMatrix() * est.q_BtoW[i].toRotationMatrix().transpose();
  c.t = gt.p_BinW[j] - c.R * est.p_BinW[i];
  return c;
}

/// A simulation folder's truth and the estimator's options for a run over it.
struct SimRun {
  Config config;
  EstimatorOptions opts;
  std::vector<TruePlane> truth;  ///< planes_gt.json
  Trajectory gt;                 ///< groundtruth.txt
};

/// `config_path` empty: the defaults; `mode` is the estimator's mode for the run.
inline SimRun load_sim_run(const std::string& dataset, const std::string& config_path, const std::string& mode) {
  SimRun r;
  r.config = config_path.empty() ? Config{} : load_config(config_path);
  load_estimator_options(r.config, r.opts);
  r.opts.mode = mode;
  r.truth = read_true_planes(std::filesystem::path(dataset) / "planes_gt.json");
  TrajectoryReadOptions ro;
  ro.keep_first_duplicate = true;
  r.gt = read_trajectory(std::filesystem::path(dataset) / "groundtruth.txt", ro);
  return r;
}

/// argv[++i], or exit 2 naming the option that lacks its value.
inline std::string option_value(int argc, char** argv, int& i) {
  if (i + 1 >= argc) {
    std::cerr << argv[i] << " needs a value\n";
    std::exit(2);
  }
  return argv[++i];
}

}  // namespace pgdvio::test
