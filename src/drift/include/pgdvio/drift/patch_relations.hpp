#pragma once
// The relation of an ordered pair of plane patches (i, j), Sec. III-F "Graph Construction":
//   θ_ij = acos|n_i·n_j| ∈ [0, π/2]                 angle of the normals
//   d_ij = min over p ∈ i, q ∈ j of |p − q|         minimum 3D distance between the patches
//   c_ij = parallel      if θ_ij ≤ δθ
//          separation    else if patch j does not reach the infinite plane of i
//          intersection  otherwise (the infinite plane of i splits or touches patch j)
//   o_ij = area(proj_j(i) ∩ j)  if i and j are parallel and the projection of i onto the plane of
//                                j overlaps j (m²),
//          −gap(proj_j(i), j)   otherwise: minus the in-plane distance between the hulls (m), 0
//                                when the projection meets j.
// The asymmetry is in c and o (c_ij ≠ c_ji, o_ij ≠ o_ji). The paper lists d_ij ≠ d_ji too and
// calls patch j separated when "d_ji > 0"; the distance used here is the patches' true minimum
// distance, which is symmetric, and the category tests the vertices of j against plane i
// directly, which is what "patch j is split by infinite plane i" says.
// The overlap is an area only between parallel patches: the projection of i onto a plane at θ
// has area a_i cos θ, so between nearly perpendicular patches the area is noise (a 30 m² floor
// tilted by 1° projects a_i sin 1° = 0.52 m² onto a wall it stands on, where the exact value is 0),
// and the binary check rejected true matches on it (docs/drift.md). There only the gap is kept.
#include "pgdvio/drift/plane_patch.hpp"
#include "pgdvio/drift/polygon_2d.hpp"

namespace pgdvio {

enum class RelationCategory { parallel, separation, intersection };

/// The four attributes of a directed pair of patches.
struct PatchRelation {
  double theta = 0.0;  ///< θ_ij, rad
  double d = 0.0;      ///< d_ij, m
  RelationCategory c = RelationCategory::parallel;
  double o = 0.0;      ///< o_ij: overlap area (m², ≥ 0) or minus the in-plane gap (m, < 0)
};

struct PatchRelationOptions {
  double parallel_angle_deg = 10.0;  ///< δθ of the category: at most this angle is 'parallel', degrees
  /// A vertex of j within this of plane i counts as touching it (intersection), m. Hull corners
  /// come from fitted planes; 1 cm is the depth noise at a few metres.
  double touch_distance = 0.01;

  template <class V>
  void visit(V& v) {
    v("parallel_angle_deg", parallel_angle_deg, "relation category: normals within this angle are parallel, degrees");
    v("touch_distance", touch_distance, "relation category: a corner this close to a plane touches it, m");
  }
};

/// θ_ij, rad.
double normal_angle(const Vec3& n_i, const Vec3& n_j);

/// c_ij, given θ_ij.
RelationCategory relation_category(const PlanePatch& i, const PlanePatch& j, double theta,
                                   const PatchRelationOptions& options);

/// o_ij: i projected onto the plane of j against j's hull (an area only when parallel).
double projected_overlap(const PlanePatch& i, const PlanePatch& j, const PatchRelationOptions& options);

/// o_ij when θ_ij and d_ij are known. The in-plane gap is at most d_ij (projection onto plane j
/// moves no point of j and shortens every distance), so a non-parallel pair within 1 µm has gap 0
/// without any clipping.
double projected_overlap(const PlanePatch& i, const PlanePatch& j, double theta, double d,
                         const PatchRelationOptions& options);

/// Bounds of the in-plane gap of (i, j) (−o_ij when o_ij is a gap), cheap: i projected onto the
/// plane of j against j's hull, as convex_distance_bounds_2d() brackets it; the gap is also at
/// most d_ij. For deciding when the exact gap is not needed.
DistanceBounds projected_gap_bounds(const PlanePatch& i, const PlanePatch& j);
/// All four attributes of (i, j).
PatchRelation patch_relation(const PlanePatch& i, const PlanePatch& j, const PatchRelationOptions& options);

}  // namespace pgdvio
