// θ, d, c and o of Sec. III-F on exact configurations computed by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "pgdvio/drift/patch_geometry.hpp"
#include "pgdvio/drift/patch_relations.hpp"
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

}  // namespace
}  // namespace pgdvio
