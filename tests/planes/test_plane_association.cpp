// The association of an observed plane with the state's planes compares the two planes where the
// observation's patch lies (plane_gap_at), not their distances from the origin of {G}: far from
// that origin a normal 1° off moves the distance by |p|·0.017, and the same wall would be entered
// again. Near the origin the association is the one by |d − d'|.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pgdvio/core/so3.hpp"
#include "pgdvio/planes/plane_updater.hpp"
#include "pgdvio/state/state.hpp"

namespace pgdvio {
namespace {

constexpr double kDeg = M_PI / 180.0;

/// ^G Π of the plane with unit normal `n` through point `x` (n flipped so that d ≥ 0).
Vec3 plane_through(Vec3 n, const Vec3& x) {
  n.normalize();
  double d = n.dot(x);
  if (d < 0.0) {
    n = -n;
    d = -d;
  }
  return n * d;
}

PlaneUpdaterOptions at_origin() {
  PlaneUpdaterOptions o;
  o.distance_at_patch = false;
  return o;
}

PlaneUpdaterOptions at_patch() {
  PlaneUpdaterOptions o;
  o.distance_at_patch = true;
  return o;
}

TEST(PlaneGap, IsTheDifferenceOfDistancesAtTheOriginAndThePointToPlaneDistanceOnAPlane) {
  const Vec3 a = plane_through(Vec3(0.1, 1.0, 0.05), Vec3(3.0, 2.0, 0.5));
  const Vec3 b = plane_through(Vec3(-0.05, 1.0, 0.0), Vec3(1.0, 2.3, 0.0));
  EXPECT_DOUBLE_EQ(plane_gap_at(a, b, Vec3::Zero()), std::abs(a.norm() - b.norm()));
  // A point of plane a: its distance to plane b.
  const Vec3 n_a = a.normalized(), n_b = b.normalized();
  const Vec3 x = a + 4.0 * n_a.unitOrthogonal();
  EXPECT_NEAR(plane_gap_at(a, b, x), std::abs(n_b.dot(x) - b.norm()), 1e-12);
  EXPECT_NEAR(plane_gap_at(b, a, x), plane_gap_at(a, b, x), 1e-12);  // symmetric in the planes
  // Parallel planes: the same gap everywhere.
  const Vec3 c = plane_through(n_a, Vec3(3.0, 2.0, 0.5) + 0.3 * n_a);
  EXPECT_NEAR(plane_gap_at(a, c, Vec3(40.0, -7.0, 3.0)), 0.3, 1e-12);
  EXPECT_TRUE(std::isinf(plane_gap_at(Vec3::Zero(), b, x)));
}

// A corridor wall y = 2 seen 30 m down the corridor from where the run began, its normal 1° off
// (turned about the vertical) and its offset 2 cm off at the patch: the same wall.
TEST(PlaneAssociation, AWallThirtyMetresFromTheOriginWithANormalOneDegreeOffIsItsLandmark) {
  const Vec3 patch(30.0, 2.0, 1.0);
  const std::map<long, Vec3> map{{7, plane_through(Vec3::UnitY(), Vec3(0.0, 2.0, 0.0))},
                                 {8, plane_through(Vec3::UnitX(), Vec3(45.0, 0.0, 0.0))}};
  const Vec3 n_obs = exp_so3(Vec3(0.0, 0.0, 1.0 * kDeg)) * Vec3::UnitY();
  const Vec3 x_obs = patch + Vec3(0.0, 0.02, 0.0);
  const Vec3 obs = plane_through(n_obs, x_obs);
  const PlaneUpdater planes{at_patch()};
  EXPECT_EQ(planes.associate(map, obs, x_obs), std::optional<long>(7));
  // About the origin of {G} the distances differ by 30·sin 1° = 0.52 m, past the 0.15 m gate:
  // the old association entered the wall again.
  EXPECT_GT(std::abs(obs.norm() - map.at(7).norm()), 0.5);
  EXPECT_EQ(PlaneUpdater(at_origin()).associate(map, obs, x_obs), std::nullopt);
}

// Two parallel walls 0.3 m apart beside the camera, 30 m from the origin: an observation of one
// is never taken for the other, with or without a normal error.
TEST(PlaneAssociation, TwoParallelWallsThirtyCentimetresApartStayDistinct) {
  const Vec3 n = Vec3::UnitY();
  const std::map<long, Vec3> both{{1, plane_through(n, Vec3(0.0, 2.0, 0.0))}, {2, plane_through(n, Vec3(0.0, 2.3, 0.0))}};
  const std::map<long, Vec3> first{{1, both.at(1)}};
  const PlaneUpdater planes{at_patch()};
  for (double err_deg : {0.0, 1.0, -1.0}) {
    const Vec3 n_obs = exp_so3(Vec3(0.0, 0.0, err_deg * kDeg)) * n;
    for (double x : {-2.0, 0.0, 30.0}) {
      const Vec3 at_first(x, 2.0, 1.0), at_second(x, 2.3, 1.0);
      EXPECT_EQ(planes.associate(both, plane_through(n_obs, at_second), at_second), std::optional<long>(2))
          << err_deg << "° at x " << x;
      EXPECT_EQ(planes.associate(both, plane_through(n_obs, at_first), at_first), std::optional<long>(1))
          << err_deg << "° at x " << x;
      // The second wall with only the first in the map: a new plane, not the first.
      EXPECT_EQ(planes.associate(first, plane_through(n_obs, at_second), at_second), std::nullopt)
          << err_deg << "° at x " << x;
    }
  }
}

// A room about the origin of {G} (walls 2 m away, a cabinet face 0.5 m in front of one, a table
// top 0.8 m above the floor): observations of its planes, up to 1° and 3 cm off, and of planes it
// does not hold are associated as |d − d'| associated them, every time.
TEST(PlaneAssociation, NearTheOriginTheResultIsTheOneAboutTheOrigin) {
  struct P {
    Vec3 n, x;
  };
  const std::vector<P> room{{Vec3::UnitX(), Vec3(2.0, 0.0, 0.0)},   {-Vec3::UnitX(), Vec3(-2.0, 0.0, 0.0)},
                            {Vec3::UnitY(), Vec3(0.0, 2.0, 0.0)},   {-Vec3::UnitY(), Vec3(0.0, -2.0, 0.0)},
                            {-Vec3::UnitZ(), Vec3(0.0, 0.0, -1.0)}, {Vec3::UnitZ(), Vec3(0.0, 0.0, 1.5)},
                            {Vec3::UnitX(), Vec3(1.5, 0.0, 0.0)},   {-Vec3::UnitZ(), Vec3(0.0, 0.0, -0.2)}};
  std::map<long, Vec3> map;
  for (std::size_t i = 0; i < room.size(); ++i) map[static_cast<long>(i)] = plane_through(room[i].n, room[i].x);
  // Planes the map does not hold: 0.3 m and more from every parallel one.
  const std::vector<P> absent{{Vec3::UnitY(), Vec3(0.0, 1.5, 0.0)}, {-Vec3::UnitZ(), Vec3(0.0, 0.0, -0.55)},
                              {Vec3(1.0, 1.0, 0.0), Vec3(1.0, 1.0, 0.0)}};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const PlaneUpdater gap_at_patch{at_patch()}, about_origin{at_origin()};
  int associated = 0, cases = 0;
  for (int k = 0; k < 400; ++k) {
    const bool in_map = k % 4 != 0;
    const P& p = in_map ? room[k % room.size()] : absent[k % absent.size()];
    const Vec3 axis = Vec3(u(rng), u(rng), u(rng)).normalized();
    const Vec3 n_obs = exp_so3(axis * (1.0 * kDeg * std::abs(u(rng)))) * p.n;
    // A patch point on the plane within 1.5 m of its closest point to the origin.
    const Vec3 t1 = p.n.unitOrthogonal(), t2 = p.n.cross(t1);
    const Vec3 x = p.x + 1.5 * (u(rng) * t1 + u(rng) * t2) * M_SQRT1_2 + 0.03 * u(rng) * p.n;
    const Vec3 obs = plane_through(n_obs, x);
    const std::optional<long> a = gap_at_patch.associate(map, obs, x), b = about_origin.associate(map, obs, x);
    EXPECT_EQ(a, b) << "case " << k;
    if (in_map) {
      EXPECT_EQ(a, std::optional<long>(static_cast<long>(k % room.size()))) << "case " << k;
    } else {
      EXPECT_EQ(a, std::nullopt) << "case " << k;
    }
    associated += a.has_value();
    ++cases;
  }
  EXPECT_EQ(associated, 300);
  EXPECT_EQ(cases, 400);
}

/// How a wall 2 m in front of a still camera is associated when it is seen in frames 0-2, then
/// not for `gap` frames, then once more: that last frame's counters. With `merge_and_see_again`,
/// a landmark the last frame started is then merged into the first one (as the drift stage does
/// at a detection) and the wall is seen in one more frame, whose counters are returned.
PlaneUpdateStats seen_again_after(int gap, const PlaneUpdaterOptions& po, bool merge_and_see_again = false) {
  StateOptions so;
  so.estimate_extrinsics = so.estimate_time_offset = false;
  State state(so, SensorCalibration{});
  state.set_imu(ImuState{});
  state.set_imu_covariance(Mat15::Identity() * 1e-6);
  PlaneUpdater planes(po);
  PlaneObservation wall;
  wall.n = Vec3::UnitZ();
  wall.d = 2.0;
  wall.Pi_C = wall.n * wall.d;
  wall.cov_Pi = 1e-4 * Mat3::Identity();
  wall.area = 3.0;
  PlaneUpdateStats last;
  const int frames = 3 + gap + 1;
  for (int k = 0; k < frames; ++k) {
    const Timestamp t = seconds_to_ns(0.1 * (k + 1));
    state.clone(t);
    const bool seen = k < 3 || k == frames - 1;
    last = planes.update(state, seen ? std::vector<PlaneObservation>{wall} : std::vector<PlaneObservation>{}, t);
    if (state.clones().size() > 5) state.marginalize_clone(*state.oldest_clone());
  }
  if (!merge_and_see_again) return last;
  EXPECT_EQ(state.planes().size(), 2u);
  if (state.planes().size() != 2u) return last;
  planes.merge(state.planes().rbegin()->first, state.planes().begin()->first);  // newer into older
  const Timestamp t = seconds_to_ns(0.1 * (frames + 1));
  state.clone(t);
  return planes.update(state, {wall}, t);
}

// A landmark unseen for longer than max_unseen_frames takes no association: the plane seen again
// starts a new landmark (the drift stage's to match with the old one, which its global map
// holds). Seen again within the limit, or with no limit, it is the same landmark.
TEST(PlaneAssociation, ALandmarkUnseenForLongerThanTheLimitIsNotAssociated) {
  PlaneUpdaterOptions po = at_patch();
  po.min_observations = 1;
  const PlaneUpdateStats no_limit = seen_again_after(30, po);
  EXPECT_EQ(no_limit.associated, 1);
  EXPECT_EQ(no_limit.updated, 1);
  EXPECT_EQ(no_limit.added, 0);
  po.max_unseen_frames = 20;
  const PlaneUpdateStats past_limit = seen_again_after(30, po);
  EXPECT_EQ(past_limit.associated, 0);
  EXPECT_EQ(past_limit.added, 1);
  const PlaneUpdateStats within_limit = seen_again_after(15, po);
  EXPECT_EQ(within_limit.associated, 1);
  EXPECT_EQ(within_limit.added, 0);
  // The new landmark matched to the old one and merged into it: the old one takes the wall again
  // (it is not entered a third time).
  const PlaneUpdateStats after_merge = seen_again_after(30, po, true);
  EXPECT_EQ(after_merge.merged, 1);
  EXPECT_EQ(after_merge.associated, 1);
  EXPECT_EQ(after_merge.updated, 1);
  EXPECT_EQ(after_merge.added, 0);
}

}  // namespace
}  // namespace pgdvio
