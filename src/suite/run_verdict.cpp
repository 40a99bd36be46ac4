#include "pgdvio/suite/run_verdict.hpp"

#include <fmt/format.h>

#include <cmath>

namespace pgdvio::suite {

RunVerdict judge_run(const EvaluationSpec& spec, const TrajectoryFacts& f) {
  if (!std::isfinite(f.rmse_m) || !std::isfinite(f.max_error_m))
    return {true, "the estimate is not finite"};
  if (f.completeness < spec.min_completeness)
    return {true, fmt::format("incomplete: the estimate covers {:.1f} % of the sequence (needs {:.0f} %)",
                              100.0 * f.completeness, 100.0 * spec.min_completeness)};
  if (f.max_error_m > spec.max_drift_m)
    return {true, fmt::format("drift: largest position error {:.2f} m (allowed {:.2f} m)", f.max_error_m,
                              spec.max_drift_m)};
  return {};
}

}  // namespace pgdvio::suite
