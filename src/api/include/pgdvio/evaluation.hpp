#pragma once
// Trajectory files evaluated the way `pgdvio eval` does (docs/evaluation.md): TUM or EuRoC csv,
// the ground truth allowed to repeat a stamp (its first pose is kept), the estimate strict.
#include <string>

#include "pgdvio/eval/trajectory_eval.hpp"
#include "pgdvio/io/trajectory.hpp"

namespace pgdvio {

/// ATE / RPE of `est_file` against `gt_file`. Throws InputError for a bad file or when there is
/// no result (no associated pairs, no gap in segments mode, a degenerate fit).
TrajectoryEvalResult evaluate_trajectory_files(const std::string& gt_file, const std::string& est_file,
                                               const TrajectoryEvalOptions& options = {},
                                               TrajectoryReadReport* gt_report = nullptr);

}  // namespace pgdvio
