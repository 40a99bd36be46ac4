#include "pgdvio/drift/patch_relations.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pgdvio/core/assert.hpp"
#include "pgdvio/drift/patch_geometry.hpp"
#include "pgdvio/drift/polygon_2d.hpp"

namespace pgdvio {

namespace {
constexpr double kDegToRad = M_PI / 180.0;
// An overlap below this area (m²) is a touch, reported through the gap (0) instead.
constexpr double kMinOverlapArea = 1e-9;
// Patches closer than this (m) touch: their in-plane gap is 0 to within it.
constexpr double kTouchingDistance = 1e-6;
}  // namespace

double normal_angle(const Vec3& n_i, const Vec3& n_j) {
  return std::acos(std::clamp(std::abs(n_i.dot(n_j)), 0.0, 1.0));
}

RelationCategory relation_category(const PlanePatch& i, const PlanePatch& j, double theta,
                                   const PatchRelationOptions& options) {
  if (theta <= options.parallel_angle_deg * kDegToRad) return RelationCategory::parallel;
  double lo = 0.0, hi = 0.0;
  bool first = true;
  for (const Vec3& p : j.hull) {
    const double h = plane_height(i, p);
    lo = first ? h : std::min(lo, h);
    hi = first ? h : std::max(hi, h);
    first = false;
  }
  // Plane i reaches j when j's corners are on both sides of it, or one of them is on it.
  const double tol = options.touch_distance;
  return (lo <= tol && hi >= -tol) ? RelationCategory::intersection : RelationCategory::separation;
}

double projected_overlap(const PlanePatch& i, const PlanePatch& j, const PatchRelationOptions& options) {
  return projected_overlap(i, j, normal_angle(i.n, j.n), std::numeric_limits<double>::infinity(), options);
}

double projected_overlap(const PlanePatch& i, const PlanePatch& j, double theta, double d,
                         const PatchRelationOptions& options) {
  PGDVIO_ASSERT(!i.hull.empty() && !j.hull.empty());
  const bool parallel = theta <= options.parallel_angle_deg * kDegToRad;
  if (!parallel && d <= kTouchingDistance) return 0.0;
  const PlaneBasis basis = plane_basis(j.n);
  // Per-thread buffers: the binary check of a detection asks for about a thousand of these.
  thread_local std::vector<Vec2> i_on_j, j_2d;
  project_to_plane(i.hull, basis, i_on_j);
  project_to_plane(j.hull, basis, j_2d);
  if (parallel) {
    const double area = convex_intersection_area_2d(i_on_j, j_2d);
    if (area > kMinOverlapArea) return area;
  }
  return -convex_distance_2d(i_on_j, j_2d);
}

DistanceBounds projected_gap_bounds(const PlanePatch& i, const PlanePatch& j) {
  PGDVIO_ASSERT(!i.hull.empty() && !j.hull.empty());
  const PlaneBasis basis = plane_basis(j.n);
  thread_local std::vector<Vec2> i_on_j, j_2d;
  project_to_plane(i.hull, basis, i_on_j);
  project_to_plane(j.hull, basis, j_2d);
  return convex_distance_bounds_2d(i_on_j, j_2d);
}

PatchRelation patch_relation(const PlanePatch& i, const PlanePatch& j, const PatchRelationOptions& options) {
  PatchRelation r;
  r.theta = normal_angle(i.n, j.n);
  r.d = patch_distance(i, j);
  r.c = relation_category(i, j, r.theta, options);
  r.o = projected_overlap(i, j, r.theta, r.d, options);
  return r;
}

}  // namespace pgdvio
