#include "pgdvio/evaluation.hpp"

#include "pgdvio/core/error.hpp"

namespace pgdvio {

TrajectoryEvalResult evaluate_trajectory_files(const std::string& gt_file, const std::string& est_file,
                                               const TrajectoryEvalOptions& options,
                                               TrajectoryReadReport* gt_report) {
  // Mocap ground truth may repeat a stamp (TUM fr2/desk does); its first pose is the one
  // nearest-stamp association would pick anyway. Estimates stay strict.
  TrajectoryReadOptions gt_read;
  gt_read.keep_first_duplicate = true;
  const Trajectory gt = read_trajectory(gt_file, gt_read, gt_report);
  const Trajectory est = read_trajectory(est_file);
  TrajectoryEvalOutcome out = evaluate_trajectory(gt, est, options);
  if (!out.result) throw InputError(gt_file + " vs " + est_file + ": " + out.failure);
  return std::move(*out.result);
}

}  // namespace pgdvio
