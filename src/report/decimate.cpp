#include "pgdvio/report/decimate.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "pgdvio/core/assert.hpp"

namespace pgdvio {
namespace {

std::vector<std::size_t> all_indices(std::size_t n) {
  std::vector<std::size_t> idx(n);
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  return idx;
}

}  // namespace

std::vector<std::size_t> stride_indices(std::size_t n, std::size_t max_points) {
  PGDVIO_ASSERT(max_points >= 2);
  if (n <= max_points) return all_indices(n);
  // ceil((n - 1) / (max_points - 1)) leaves room for the last index.
  const std::size_t k = (n - 2) / (max_points - 1) + 1;
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < n; i += k) idx.push_back(i);
  if (idx.back() != n - 1) idx.push_back(n - 1);
  return idx;
}

std::vector<std::size_t> min_max_indices(const std::vector<double>& values, std::size_t max_points) {
  PGDVIO_ASSERT(max_points >= 4);
  const std::size_t n = values.size();
  if (n <= max_points) return all_indices(n);
  const std::size_t buckets = max_points / 2;
  std::vector<std::size_t> idx;
  idx.reserve(max_points + 2);
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t begin = b * n / buckets, end = (b + 1) * n / buckets;
    std::size_t lo = begin, hi = begin;
    bool any = false;
    for (std::size_t i = begin; i < end; ++i) {
      if (std::isnan(values[i])) continue;
      if (!any || values[i] < values[lo]) lo = i;
      if (!any || values[i] > values[hi]) hi = i;
      any = true;
    }
    if (!any) {  // a bucket of gaps stays a gap
      idx.push_back(begin);
      continue;
    }
    idx.push_back(std::min(lo, hi));
    if (lo != hi) idx.push_back(std::max(lo, hi));
  }
  if (idx.front() != 0) idx.insert(idx.begin(), 0);
  if (idx.back() != n - 1) idx.push_back(n - 1);
  return idx;
}

}  // namespace pgdvio
