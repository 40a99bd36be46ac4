#pragma once
// Pairs ground-truth and estimated poses by time, the way evo does it so numbers agree with it:
// every stamp of the shorter trajectory takes the nearest stamp of the longer one (the earlier on
// a tie), kept when they differ by at most max_dt. One pose of the longer trajectory may serve two.
#include <cstddef>
#include <vector>

#include "pgdvio/core/time.hpp"

namespace pgdvio {

struct PosePair {
  std::size_t gt = 0;   ///< index into the ground truth
  std::size_t est = 0;  ///< index into the estimate
};

/// Both stamp lists must increase strictly. Pairs come out in time order.
std::vector<PosePair> associate_stamps(const std::vector<Timestamp>& gt_stamps,
                                       const std::vector<Timestamp>& est_stamps, Timestamp max_dt);

}  // namespace pgdvio
