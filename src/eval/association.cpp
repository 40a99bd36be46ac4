#include "pgdvio/eval/association.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace pgdvio {
namespace {

std::vector<double> to_seconds(const std::vector<Timestamp>& stamps) {
  std::vector<double> s;
  s.reserve(stamps.size());
  for (Timestamp t : stamps) s.push_back(stamp_to_seconds_exact(t));
  return s;
}

/// For each stamp of `shorter`, the nearest of `longer` within max_dt: (short index, long index).
std::vector<std::pair<std::size_t, std::size_t>> nearest_matches(const std::vector<double>& shorter,
                                                                 const std::vector<double>& longer,
                                                                 double max_dt) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  if (longer.empty()) return out;
  for (std::size_t i = 0; i < shorter.size(); ++i) {
    const double t = shorter[i];
    const auto it = std::lower_bound(longer.begin(), longer.end(), t);
    std::size_t j = static_cast<std::size_t>(it - longer.begin());
    if (j == longer.size() || (j > 0 && std::fabs(longer[j - 1] - t) <= std::fabs(longer[j] - t))) {
      --j;  // The earlier stamp wins a tie, as numpy's argmin does...
      while (j > 0 && longer[j - 1] == longer[j]) --j;  // ...also among stamps equal as doubles.
    }
    if (std::fabs(longer[j] - t) <= max_dt) out.emplace_back(i, j);
  }
  return out;
}

}  // namespace

double stamp_to_seconds_exact(Timestamp t) {
  // Decimal text, then a correctly rounded parse: ns / 1e9 in floating point would round twice.
  char buf[40];
  const Timestamp a = t < 0 ? -t : t;
  const int n = std::snprintf(buf, sizeof buf, "%s%lld.%09lld", t < 0 ? "-" : "",
                              static_cast<long long>(a / kNanosPerSecond),
                              static_cast<long long>(a % kNanosPerSecond));
  double s = 0;
  std::from_chars(buf, buf + n, s);
  return s;
}

std::vector<PosePair> associate_stamps(const std::vector<Timestamp>& gt_stamps,
                                       const std::vector<Timestamp>& est_stamps, double max_dt) {
  // evo searches from the shorter trajectory; with equal lengths the estimate is the shorter.
  const bool est_longer = est_stamps.size() > gt_stamps.size();
  const std::vector<double> gt = to_seconds(gt_stamps);
  const std::vector<double> est = to_seconds(est_stamps);
  const auto matches = est_longer ? nearest_matches(gt, est, max_dt) : nearest_matches(est, gt, max_dt);
  std::vector<PosePair> pairs;
  pairs.reserve(matches.size());
  for (const auto& [s, l] : matches) pairs.push_back(est_longer ? PosePair{s, l} : PosePair{l, s});
  return pairs;
}

}  // namespace pgdvio
