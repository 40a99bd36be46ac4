#include "pgdvio/drift/curved_surface_check.hpp"

#include <algorithm>
#include <cmath>

#include "pgdvio/drift/patch_geometry.hpp"
#include "pgdvio/drift/patch_relations.hpp"
#include "pgdvio/drift/polygon_2d.hpp"

namespace pgdvio {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

Vec3 centroid(const PlanePatch& p) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& x : p.hull) c += x;
  return c / static_cast<double>(p.hull.size());
}

double radius(const PlanePatch& p, const Vec3& c) {
  double r = 0.0;
  for (const Vec3& x : p.hull) r = std::max(r, (x - c).norm());
  return r;
}

double own_area(const PlanePatch& p) {
  return p.hull.size() >= 3 ? convex_area_2d(project_to_plane(p.hull, plane_basis(p.n))) : 0.0;
}

// facets_of_one_surface() with the patches' own projected areas already known.
bool facets_given_areas(const PlanePatch& a, double area_a, const PlanePatch& b, double area_b,
                        const DriftDetectorOptions& o) {
  if (a.hull.size() < 3 || b.hull.size() < 3) return false;
  const double theta = normal_angle(a.n, b.n);
  if (theta < o.facet_min_angle_deg * kDegToRad || theta > o.facet_max_angle_deg * kDegToRad) return false;
  // Bounding spheres first: most pairs are far apart.
  const Vec3 ca = centroid(a), cb = centroid(b);
  if ((ca - cb).norm() - radius(a, ca) - radius(b, cb) > o.facet_max_distance) return false;
  if (patch_distance(a, b) > o.facet_max_distance) return false;
  // The smaller patch projected onto the larger one's plane, against the larger one's hull.
  const bool a_smaller = area_a <= area_b;
  const PlanePatch& small = a_smaller ? a : b;
  const PlanePatch& large = a_smaller ? b : a;
  const PlaneBasis basis = plane_basis(large.n);
  const std::vector<Vec2> s = project_to_plane(small.hull, basis), l = project_to_plane(large.hull, basis);
  const double projected = convex_area_2d(s);
  if (!(projected > 0.0)) return false;
  return convex_intersection_area_2d(s, l) >= o.facet_min_overlap * projected;
}

}  // namespace

bool facets_of_one_surface(const PlanePatch& a, const PlanePatch& b, const DriftDetectorOptions& o) {
  return facets_given_areas(a, own_area(a), b, own_area(b), o);
}

std::vector<bool> curved_facets(const std::vector<PlanePatch>& patches, const DriftDetectorOptions& o) {
  std::vector<double> area(patches.size());
  for (std::size_t i = 0; i < patches.size(); ++i) area[i] = own_area(patches[i]);
  std::vector<bool> facet(patches.size(), false);
  for (std::size_t i = 0; i < patches.size(); ++i)
    for (std::size_t j = i + 1; j < patches.size(); ++j) {
      if ((facet[i] && facet[j]) || !facets_given_areas(patches[i], area[i], patches[j], area[j], o)) continue;
      // The smaller one is a fit to a curved surface; the larger one too unless it is far larger:
      // a flat plane that a fit happens to cross keeps its place.
      const std::size_t s = area[i] <= area[j] ? i : j, l = s == i ? j : i;
      facet[s] = true;
      if (area[l] <= o.facet_area_ratio * area[s]) facet[l] = true;
    }
  return facet;
}

}  // namespace pgdvio
