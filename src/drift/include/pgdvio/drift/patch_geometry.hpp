#pragma once
// The geometry of plane patches (convex polygons in {G}) that the relations of Sec. III-F need:
// a 2D frame on a plane, orthogonal projection of a patch onto a plane, and the exact minimum
// distance between two patches.
#include <vector>

#include "pgdvio/core/so3.hpp"
#include "pgdvio/drift/plane_patch.hpp"

namespace pgdvio {

/// An orthonormal frame (u, v, n) of a plane: 2D coordinates of a point p are (u·p, v·p), which
/// is also the orthogonal projection of p onto the plane along n.
struct PlaneBasis {
  Vec3 u = Vec3::UnitX(), v = Vec3::UnitY(), n = Vec3::UnitZ();
};

/// A frame with normal `n` (unit).
PlaneBasis plane_basis(const Vec3& n);

/// The points projected orthogonally onto the plane of `basis`, in its 2D coordinates.
std::vector<Vec2> project_to_plane(const std::vector<Vec3>& points, const PlaneBasis& basis);
/// The same into `out` (its storage reused).
void project_to_plane(const std::vector<Vec3>& points, const PlaneBasis& basis, std::vector<Vec2>& out);

/// Signed distance of `p` to the infinite plane of `patch` (n·p − d), m.
double plane_height(const PlanePatch& patch, const Vec3& p);

/// Minimum distance between segment [a0, a1] and segment [b0, b1], m.
double segment_segment_distance(const Vec3& a0, const Vec3& a1, const Vec3& b0, const Vec3& b1);

/// Minimum distance from `p` to the patch (the convex polygon, interior included), m.
double point_patch_distance(const Vec3& p, const PlanePatch& patch);

/// Minimum distance between segment [a, b] and the patch, m (0 when it pierces the polygon).
double segment_patch_distance(const Vec3& a, const Vec3& b, const PlanePatch& patch);

/// Minimum 3D distance between two patches, m: min over p ∈ i, q ∈ j of |p − q|, 0 when they touch
/// or cross. Symmetric. A closest pair always has a point on an edge of one of the patches, so the
/// edges of each against the other polygon suffice.
double patch_distance(const PlanePatch& i, const PlanePatch& j);

/// The patch moved by x ↦ R x + t (corners, normal and distance; n flipped, with the corner order,
/// when that keeps d ≥ 0).
PlanePatch moved_patch(const PlanePatch& p, const Mat3& R, const Vec3& t);

/// The part of patch `j` that `view` covers: j's hull clipped, in j's plane, to the orthogonal
/// projection of view's hull onto it (the same id, n and d; area that of the part). The hull is
/// empty when they do not overlap.
PlanePatch part_seen(const PlanePatch& j, const PlanePatch& view);

}  // namespace pgdvio
