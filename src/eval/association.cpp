#include "pgdvio/eval/association.hpp"

#include <algorithm>

namespace pgdvio {
namespace {

/// For each stamp of `shorter`, the nearest of `longer` within max_dt: (short index, long index).
std::vector<std::pair<std::size_t, std::size_t>> nearest_matches(const std::vector<Timestamp>& shorter,
                                                                 const std::vector<Timestamp>& longer,
                                                                 Timestamp max_dt) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  if (longer.empty()) return out;
  for (std::size_t i = 0; i < shorter.size(); ++i) {
    const Timestamp t = shorter[i];
    const auto it = std::lower_bound(longer.begin(), longer.end(), t);
    std::size_t j = static_cast<std::size_t>(it - longer.begin());
    if (j == longer.size()) {
      j = longer.size() - 1;
    } else if (j > 0 && t - longer[j - 1] <= longer[j] - t) {
      --j;  // The earlier stamp wins a tie, as numpy's argmin does.
    }
    const Timestamp d = longer[j] > t ? longer[j] - t : t - longer[j];
    if (d <= max_dt) out.emplace_back(i, j);
  }
  return out;
}

}  // namespace

std::vector<PosePair> associate_stamps(const std::vector<Timestamp>& gt_stamps,
                                       const std::vector<Timestamp>& est_stamps, Timestamp max_dt) {
  // evo searches from the shorter trajectory; with equal lengths the estimate is the shorter.
  const bool est_longer = est_stamps.size() > gt_stamps.size();
  const auto matches = est_longer ? nearest_matches(gt_stamps, est_stamps, max_dt)
                                  : nearest_matches(est_stamps, gt_stamps, max_dt);
  std::vector<PosePair> pairs;
  pairs.reserve(matches.size());
  for (const auto& [s, l] : matches) pairs.push_back(est_longer ? PosePair{s, l} : PosePair{l, s});
  return pairs;
}

}  // namespace pgdvio
