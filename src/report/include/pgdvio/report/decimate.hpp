#pragma once
// Thinning long series for the report, so that an hour-long run stays a file of a few MB that a
// browser opens at once. Both keep the first and the last sample.
#include <cstddef>
#include <vector>

namespace pgdvio {

/// Indices of every k-th of n samples, k the smallest stride giving at most max_points (n itself
/// when n ≤ max_points), plus the last. For paths: a pose every k frames still draws the shape.
std::vector<std::size_t> stride_indices(std::size_t n, std::size_t max_points);

/// Indices for a time series of `values` in at most max_points samples: the samples are cut into
/// max_points / 2 consecutive buckets and each bucket keeps its smallest and largest value (in
/// time order), so peaks, such as one slow frame or an error spike, survive thinning. NaN values
/// are never chosen as extremes. All indices when n ≤ max_points.
std::vector<std::size_t> min_max_indices(const std::vector<double>& values, std::size_t max_points);

}  // namespace pgdvio
