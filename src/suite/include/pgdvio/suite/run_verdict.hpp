#pragma once
// Whether a run failed, by the paper's rule (Sec. V-A, under Table I): a method fails on a
// sequence when "the estimated trajectory is less than 50% complete or drifts larger than 10 m".
// Complete = the estimate's time span over the sequence's; drift = the largest position error
// after alignment. Both thresholds are the suite's (evaluation: min_completeness, max_drift).
#include <string>

#include "pgdvio/suite/suite.hpp"

namespace pgdvio::suite {

struct TrajectoryFacts {
  double completeness = 0.0;  ///< estimate's time span / the sequence's frame time span
  double max_error_m = 0.0;   ///< largest ATE translation error after alignment, m
  double rmse_m = 0.0;        ///< RMSE ATE, m
};

struct RunVerdict {
  bool failed = false;
  std::string reason;  ///< why, for results.json ("" when it did not fail)
};

RunVerdict judge_run(const EvaluationSpec& spec, const TrajectoryFacts& facts);

}  // namespace pgdvio::suite
