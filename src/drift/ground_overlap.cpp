#include "pgdvio/drift/ground_overlap.hpp"

#include "pgdvio/drift/patch_geometry.hpp"
#include "pgdvio/drift/polygon_2d.hpp"

namespace pgdvio {

namespace {
std::vector<Vec2> footprint_points(const std::vector<const PlanePatch*>& set, const PlaneBasis& ground) {
  std::vector<Vec2> pts;
  for (const PlanePatch* p : set) {
    const std::vector<Vec2> q = project_to_plane(p->hull, ground);
    pts.insert(pts.end(), q.begin(), q.end());
  }
  return pts;
}
}  // namespace

GroundOverlap ground_overlap(const std::vector<const PlanePatch*>& A, const std::vector<const PlanePatch*>& M,
                             const std::vector<const PlanePatch*>& view, const Vec3& up_G) {
  GroundOverlap g;
  const PlaneBasis ground = plane_basis(up_G);
  const std::vector<Vec2> pa = footprint_points(A, ground), pm = footprint_points(M, ground),
                          pv = footprint_points(view, ground);
  if (pa.size() < 3 || pm.size() < 3 || pv.size() < 3) return g;
  const std::vector<Vec2> a = convex_hull_2d(pa);
  const std::vector<Vec2> m = convex_intersection_2d(convex_hull_2d(pm), convex_hull_2d(pv));
  g.a_A = convex_area_2d(a);
  g.a_M = convex_area_2d(m);
  g.o_AM = convex_intersection_area_2d(a, m);
  return g;
}

}  // namespace pgdvio
