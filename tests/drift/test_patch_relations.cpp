// θ, d, c and o of Sec. III-F on exact configurations computed by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "pgdvio/drift/patch_geometry.hpp"
#include "pgdvio/drift/patch_relations.hpp"
#include "pgdvio/drift/polygon_2d.hpp"
#include "plane_scenes.hpp"

namespace pgdvio {
namespace {

using test::slab;
using test::wall;
const PatchRelationOptions kOpts;

TEST(PatchRelations, ParallelOverlapping) {
  // Floor [0,2]² at z = 0 under a square [1,3]² at z = 1: the projections share [1,2]².
  const PlanePatch i = slab(1, 0, 0, 2, 2, 0.0), j = slab(2, 1, 1, 3, 3, 1.0);
  const PatchRelation ij = patch_relation(i, j, kOpts), ji = patch_relation(j, i, kOpts);
  EXPECT_NEAR(ij.theta, 0.0, 1e-12);
  EXPECT_NEAR(ij.d, 1.0, 1e-12);
  EXPECT_NEAR(ji.d, 1.0, 1e-12);
  EXPECT_EQ(ij.c, RelationCategory::parallel);
  EXPECT_NEAR(ij.o, 1.0, 1e-9);
  EXPECT_NEAR(ji.o, 1.0, 1e-9);
}

TEST(PatchRelations, ParallelSeparated) {
  // [0,1]² at z = 0 and [3,4]×[0,1] at z = 0.5: the closest points are 2 m apart in x, 0.5 m in z;
  // in the plane the hulls are 2 m apart.
  const PlanePatch i = slab(1, 0, 0, 1, 1, 0.0), j = slab(2, 3, 0, 4, 1, 0.5);
  const PatchRelation ij = patch_relation(i, j, kOpts);
  EXPECT_NEAR(ij.theta, 0.0, 1e-12);
  EXPECT_NEAR(ij.d, std::sqrt(4.25), 1e-12);
  EXPECT_EQ(ij.c, RelationCategory::parallel);
  EXPECT_NEAR(ij.o, -2.0, 1e-9);
}

TEST(PatchRelations, PerpendicularTouching) {
  // A wall standing on the edge x = 2 of the floor [0,2]²: touching, both ways.
  const PlanePatch floor = slab(1, 0, 0, 2, 2, 0.0), w = wall(2, 2, 0, 2, 2, 0.0, 1.0);
  const PatchRelation fw = patch_relation(floor, w, kOpts), wf = patch_relation(w, floor, kOpts);
  EXPECT_NEAR(fw.theta, M_PI / 2, 1e-12);
  EXPECT_NEAR(fw.d, 0.0, 1e-12);
  EXPECT_EQ(fw.c, RelationCategory::intersection);  // the wall touches the floor's plane
  EXPECT_EQ(wf.c, RelationCategory::intersection);  // the floor touches the wall's plane
  EXPECT_NEAR(fw.o, 0.0, 1e-12);  // the floor seen edge-on lies on the wall's bottom edge
  EXPECT_NEAR(wf.o, 0.0, 1e-12);
}

TEST(PatchRelations, PerpendicularSeparatedIsAsymmetric) {
  // The wall stands at x = 3 on the floor's plane, 1 m beyond the floor's edge.
  const PlanePatch floor = slab(1, 0, 0, 2, 2, 0.0), w = wall(2, 3, 0, 3, 2, 0.0, 1.0);
  const PatchRelation fw = patch_relation(floor, w, kOpts), wf = patch_relation(w, floor, kOpts);
  EXPECT_NEAR(fw.d, 1.0, 1e-12);
  EXPECT_NEAR(wf.d, 1.0, 1e-12);
  EXPECT_EQ(fw.c, RelationCategory::intersection);  // the floor's infinite plane touches the wall
  EXPECT_EQ(wf.c, RelationCategory::separation);    // the wall's plane x = 3 misses the floor
  EXPECT_NEAR(fw.o, 0.0, 1e-12);   // the floor on the wall's plane: the wall's bottom edge line
  EXPECT_NEAR(wf.o, -1.0, 1e-12);  // the wall on the floor's plane: the segment x = 3, 1 m off
}

TEST(PatchRelations, Crossing) {
  // A wall through the middle of the floor (x = 1, z from −1 to 1), and one tilted by 45°.
  const PlanePatch floor = slab(1, 0, 0, 2, 2, 0.0), w = wall(2, 1, 0, 1, 2, -1.0, 1.0);
  const PatchRelation fw = patch_relation(floor, w, kOpts), wf = patch_relation(w, floor, kOpts);
  EXPECT_NEAR(fw.theta, M_PI / 2, 1e-12);
  EXPECT_NEAR(fw.d, 0.0, 1e-12);
  EXPECT_EQ(fw.c, RelationCategory::intersection);
  EXPECT_EQ(wf.c, RelationCategory::intersection);
  EXPECT_NEAR(wf.o, 0.0, 1e-12);
  // Tilted by 45° about the y axis, corners (0.5,0,−0.5), (0.5,2,−0.5), (1.5,2,0.5), (1.5,0,0.5):
  // it crosses the floor's plane along x = 1.
  const PlanePatch tilt = test::rect_patch(3, Vec3(0.5, 0, -0.5), Vec3(0, 2, 0), Vec3(1, 0, 1));
  const PatchRelation ft = patch_relation(floor, tilt, kOpts);
  EXPECT_NEAR(ft.theta, M_PI / 4, 1e-12);
  EXPECT_NEAR(ft.d, 0.0, 1e-12);
  EXPECT_EQ(ft.c, RelationCategory::intersection);
  // Not parallel (45°): o is the in-plane gap of the floor projected onto the tilted plane, 0, as
  // they cross. Had the tilt been within the parallel angle, it would be the overlap area: in
  // the tilted plane's coordinates (y, s = (x + z)/√2) both are [0,2] × [0,√2], area 2√2.
  EXPECT_NEAR(ft.o, 0.0, 1e-12);
  PatchRelationOptions wide;
  wide.parallel_angle_deg = 50.0;
  EXPECT_NEAR(patch_relation(floor, tilt, wide).o, 2.0 * std::sqrt(2.0), 1e-9);
}

TEST(PatchGeometry, DistancesOfPointsAndSegments) {
  const PlanePatch floor = slab(1, 0, 0, 2, 2, 0.0);
  EXPECT_NEAR(point_patch_distance(Vec3(1, 1, 3), floor), 3.0, 1e-12);
  EXPECT_NEAR(point_patch_distance(Vec3(3, 1, 0), floor), 1.0, 1e-12);
  EXPECT_NEAR(point_patch_distance(Vec3(3, 3, 1), floor), std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(segment_patch_distance(Vec3(1, 1, -1), Vec3(1, 1, 1), floor), 0.0, 1e-12);  // pierces
  EXPECT_NEAR(segment_segment_distance(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, -1, 1), Vec3(0.5, 1, 1)), 1.0, 1e-12);
  EXPECT_NEAR(segment_segment_distance(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(3, 0, 0)), 1.0, 1e-12);
}

// A wall 10 × 2.7 m and a view of it (x 2..5, z 0.5..3, 2 cm in front of it): the part of
// the wall the view covers is x 2..5, z 0.5..2.7 (the view's projection cut at the wall's top),
// on the wall's plane; a view beside the wall covers nothing.
TEST(PatchGeometry, PartSeenIsTheWallClippedToTheViewsProjection) {
  const PlanePatch w = wall(1, 0, 0, 10, 0, 0, 2.7);
  const PlanePatch view = wall(2, 2, 0.02, 5, 0.02, 0.5, 3.0);
  const PlanePatch part = part_seen(w, view);
  EXPECT_EQ(part.id, 1);
  EXPECT_NEAR(part.area, 3.0 * 2.2, 1e-9);
  for (const Vec3& x : part.hull) {
    EXPECT_NEAR(plane_height(w, x), 0.0, 1e-12);
    EXPECT_GE(x.x(), 2.0 - 1e-9);
    EXPECT_LE(x.x(), 5.0 + 1e-9);
    EXPECT_GE(x.z(), 0.5 - 1e-9);
    EXPECT_LE(x.z(), 2.7 + 1e-9);
  }
  // Counter-clockwise about the normal, as every hull.
  double twice_area = 0.0;
  for (std::size_t i = 0; i < part.hull.size(); ++i) twice_area += w.n.dot(part.hull[i].cross(part.hull[(i + 1) % part.hull.size()]));
  EXPECT_NEAR(0.5 * twice_area, part.area, 1e-9);
  EXPECT_TRUE(part_seen(w, wall(3, 11, 0, 12, 0, 0, 2.7)).hull.empty());
}

// moved_patch turns and shifts corners, normal and distance together, and keeps d ≥ 0.
TEST(PatchGeometry, MovedPatchKeepsThePlaneThroughItsCorners) {
  const PlanePatch w = wall(1, 0, 1, 4, 1, 0, 2.7);  // the plane y = 1 (n = −y or +y, d = 1)
  const PlanePatch m = moved_patch(w, test::yaw(90.0), Vec3(0.5, 0.0, 0.2));
  EXPECT_NEAR(m.d, 0.5, 1e-12);  // x ↦ (−y, x): y = 1 becomes x = −1, then shifted to x = −0.5
  EXPECT_GE(m.d, 0.0);
  for (const Vec3& x : m.hull) EXPECT_NEAR(plane_height(m, x), 0.0, 1e-12);
  const PlanePatch far = moved_patch(w, Mat3::Identity(), Vec3(0.0, -3.0, 0.0));  // y = −2: n flips
  EXPECT_NEAR(far.d, 2.0, 1e-12);
  for (const Vec3& x : far.hull) EXPECT_NEAR(plane_height(far, x), 0.0, 1e-12);
}

// Random convex patches: a polygon of 3-8 corners in a random plane, sized `r` m around `c`.
PlanePatch random_patch(std::mt19937& rng, long id, double spread, double r) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vec3 n = Vec3(u(rng), u(rng), u(rng)).normalized(), c = spread * Vec3(u(rng), u(rng), u(rng));
  const PlaneBasis b = plane_basis(n);
  std::vector<Vec2> pts;
  const int m = 3 + static_cast<int>(rng() % 6);
  for (int k = 0; k < m; ++k) pts.emplace_back(r * u(rng), r * u(rng));
  PlanePatch p;
  p.id = id;
  p.n = n;
  p.d = n.dot(c);
  for (const Vec2& q : convex_hull_2d(pts)) p.hull.push_back(c + b.u * q.x() + b.v * q.y());
  if (p.d < 0.0) {
    p.n = -p.n;
    p.d = -p.d;
    std::reverse(p.hull.begin(), p.hull.end());
  }
  return p;
}

// patch_distance skips the corners and edge pairs whose bounding boxes are farther apart than
// its best so far; the minimum must be the one over all of them, as computed here without skipping.
TEST(PatchGeometry, PatchDistanceIsTheMinimumOverAllCornersAndEdgePairs) {
  std::mt19937 rng(11);
  int apart = 0;
  for (int k = 0; k < 400; ++k) {
    const PlanePatch i = random_patch(rng, 1, 3.0, 1.0), j = random_patch(rng, 2, 3.0, 1.0);
    if (i.hull.size() < 3 || j.hull.size() < 3) continue;
    double all = std::numeric_limits<double>::infinity();
    for (const Vec3& p : i.hull) all = std::min(all, point_patch_distance(p, j));
    for (const Vec3& p : j.hull) all = std::min(all, point_patch_distance(p, i));
    for (std::size_t a = 0; a < i.hull.size(); ++a)
      all = std::min(all, segment_patch_distance(i.hull[a], i.hull[(a + 1) % i.hull.size()], j));
    for (std::size_t b = 0; b < j.hull.size(); ++b)
      all = std::min(all, segment_patch_distance(j.hull[b], j.hull[(b + 1) % j.hull.size()], i));
    EXPECT_NEAR(patch_distance(i, j), all, 1e-12) << k;
    EXPECT_NEAR(patch_distance(j, i), all, 1e-12) << k;
    apart += all > 0.0;
  }
  EXPECT_GT(apart, 200);  // most pairs are apart, so the skipping is exercised
}

// The cheap bounds of the in-plane gap bracket the exact one (Boost's), and meet it when the
// closest pair is a corner against an edge; they decide the binary check's Δo without clipping.
TEST(PatchGeometry, GapBoundsBracketTheExactGap) {
  std::mt19937 rng(12);
  int met = 0, tight = 0, n = 0;
  for (int k = 0; k < 400; ++k) {
    const PlanePatch i = random_patch(rng, 1, 2.0, 1.0), j = random_patch(rng, 2, 2.0, 1.0);
    if (i.hull.size() < 3 || j.hull.size() < 3) continue;
    const double gap = -projected_overlap(i, j, M_PI / 2, std::numeric_limits<double>::infinity(), kOpts);
    const DistanceBounds b = projected_gap_bounds(i, j);
    EXPECT_LE(b.lower, gap + 1e-12) << k;
    EXPECT_GE(b.upper, gap - 1e-12) << k;
    met += b.upper == 0.0;
    tight += b.upper - b.lower < 1e-9 && b.upper > 0.0;
    ++n;
  }
  EXPECT_GT(met, n / 10);
  EXPECT_GT(tight, n / 4);
  // A wall beside a floor: the wall projects onto the floor's plane as its foot, 1 m from the
  // floor's edge, a corner-against-edge pair: both bounds are the gap.
  const PlanePatch floor = slab(1, 0, 0, 4, 3, 0), w = wall(2, 5, 0, 5, 3, 0, 2.5);
  const DistanceBounds b = projected_gap_bounds(w, floor);
  EXPECT_NEAR(b.lower, 1.0, 1e-12);
  EXPECT_NEAR(b.upper, 1.0, 1e-12);
  // The floor projects onto the wall's plane as a segment on its foot: they meet.
  EXPECT_EQ(projected_gap_bounds(floor, w).upper, 0.0);
}

}  // namespace
}  // namespace pgdvio
