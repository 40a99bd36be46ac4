#pragma once
// Summary statistics of a list of errors, defined like evo's (std is the population deviation).
#include <cstddef>
#include <vector>

namespace pgdvio {

struct ErrorStats {
  std::size_t count = 0;
  double rmse = 0, mean = 0, median = 0, std = 0, min = 0, max = 0, sse = 0;
};

/// Median of an even count is the mean of the two middle values. All zeros when empty.
ErrorStats compute_error_stats(std::vector<double> errors);

}  // namespace pgdvio
