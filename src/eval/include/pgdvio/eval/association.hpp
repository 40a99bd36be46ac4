#pragma once
// Pairs ground-truth and estimated poses by time, the way evo does it so numbers agree with it:
// every stamp of the shorter trajectory takes the nearest stamp of the longer one (the earlier on
// a tie), kept when they differ by at most max_dt. One pose of the longer trajectory may serve two.
// The distances are computed as evo computes them, in double-precision seconds: with stamps near
// 1.3e9 s a double resolves only ~0.2 us, so an exact nanosecond comparison would break some
// near-ties the other way and change which pose is paired.
#include <cstddef>
#include <vector>

#include "pgdvio/core/time.hpp"

namespace pgdvio {

struct PosePair {
  std::size_t gt = 0;   ///< index into the ground truth
  std::size_t est = 0;  ///< index into the estimate
};

/// Both stamp lists must increase strictly. Pairs come out in time order.
/// max_dt in seconds.
std::vector<PosePair> associate_stamps(const std::vector<Timestamp>& gt_stamps,
                                       const std::vector<Timestamp>& est_stamps, double max_dt);

/// The double nearest to t in seconds: what parsing the stamp's decimal text as a double gives.
double stamp_to_seconds_exact(Timestamp t);

}  // namespace pgdvio
