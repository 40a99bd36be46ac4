#include "pgdvio/drift/patch_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pgdvio/core/assert.hpp"
#include "pgdvio/drift/polygon_2d.hpp"

namespace pgdvio {

PlaneBasis plane_basis(const Vec3& n) {
  PlaneBasis b;
  b.n = n.normalized();
  // The axis least aligned with n gives a well-conditioned first in-plane direction.
  Eigen::Index k = 0;
  b.n.cwiseAbs().minCoeff(&k);
  b.u = b.n.cross(Vec3::Unit(k)).normalized();
  b.v = b.n.cross(b.u);
  return b;
}

std::vector<Vec2> project_to_plane(const std::vector<Vec3>& points, const PlaneBasis& basis) {
  std::vector<Vec2> out;
  project_to_plane(points, basis, out);
  return out;
}

void project_to_plane(const std::vector<Vec3>& points, const PlaneBasis& basis, std::vector<Vec2>& out) {
  out.clear();
  out.reserve(points.size());
  for (const Vec3& p : points) out.emplace_back(basis.u.dot(p), basis.v.dot(p));
}

double plane_height(const PlanePatch& patch, const Vec3& p) { return patch.n.dot(p) - patch.d; }

double segment_segment_distance(const Vec3& a0, const Vec3& a1, const Vec3& b0, const Vec3& b1) {
  // Closest points a0 + s·da, b0 + t·db with s, t ∈ [0, 1]: minimize over s for the clamped t and
  // back (the squared distance is a convex quadratic in (s, t)).
  const Vec3 da = a1 - a0, db = b1 - b0, r = a0 - b0;
  const double aa = da.squaredNorm(), bb = db.squaredNorm(), ab = da.dot(db);
  const double ar = da.dot(r), br = db.dot(r);
  constexpr double kTiny = 1e-18;
  double s = 0.0, t = 0.0;
  if (aa <= kTiny && bb <= kTiny) return r.norm();
  if (aa <= kTiny) {
    t = std::clamp(br / bb, 0.0, 1.0);
  } else if (bb <= kTiny) {
    s = std::clamp(-ar / aa, 0.0, 1.0);
  } else {
    const double den = aa * bb - ab * ab;  // ≥ 0; 0 for parallel segments
    s = den > kTiny * aa * bb ? std::clamp((ab * br - ar * bb) / den, 0.0, 1.0) : 0.0;
    t = (ab * s + br) / bb;
    if (t < 0.0) {
      t = 0.0;
      s = std::clamp(-ar / aa, 0.0, 1.0);
    } else if (t > 1.0) {
      t = 1.0;
      s = std::clamp((ab - ar) / aa, 0.0, 1.0);
    }
  }
  return (r + s * da - t * db).norm();
}

namespace {

// Whether the projection of `p` onto the patch's plane lies inside its convex polygon (boundary
// included). The sign of each edge's cross product must not change; either orientation works.
bool inside_patch(const Vec3& p, const PlanePatch& patch) {
  const std::size_t n = patch.hull.size();
  if (n < 3) return false;
  int sign = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3& a = patch.hull[k];
    const Vec3& b = patch.hull[(k + 1) % n];
    const double c = patch.n.dot((b - a).cross(p - a));
    const double tol = 1e-12 * (b - a).squaredNorm();
    if (std::abs(c) <= tol) continue;
    const int s = c > 0 ? 1 : -1;
    if (sign != 0 && s != sign) return false;
    sign = s;
  }
  return true;
}

double boundary_distance(const Vec3& p, const PlanePatch& patch) {
  double best = std::numeric_limits<double>::infinity();
  const std::size_t n = patch.hull.size();
  for (std::size_t k = 0; k < n; ++k)
    best = std::min(best, segment_segment_distance(p, p, patch.hull[k], patch.hull[(k + 1) % n]));
  return best;
}

}  // namespace

double point_patch_distance(const Vec3& p, const PlanePatch& patch) {
  PGDVIO_ASSERT(!patch.hull.empty());
  if (inside_patch(p, patch)) return std::abs(plane_height(patch, p));
  return boundary_distance(p, patch);
}

double segment_patch_distance(const Vec3& a, const Vec3& b, const PlanePatch& patch) {
  PGDVIO_ASSERT(!patch.hull.empty());
  const double ha = plane_height(patch, a), hb = plane_height(patch, b);
  if ((ha <= 0.0 && hb >= 0.0) || (ha >= 0.0 && hb <= 0.0)) {
    // The segment meets the infinite plane; where it does (any point if it lies in it, which the
    // edge distances below then cover) decides whether it pierces the polygon.
    if (ha != hb) {
      const Vec3 x = a + (ha / (ha - hb)) * (b - a);
      if (inside_patch(x, patch)) return 0.0;
    }
  }
  double best = std::min(point_patch_distance(a, patch), point_patch_distance(b, patch));
  const std::size_t n = patch.hull.size();
  for (std::size_t k = 0; k < n; ++k)
    best = std::min(best, segment_segment_distance(a, b, patch.hull[k], patch.hull[(k + 1) % n]));
  return best;
}

namespace {

// Whether edge [a, b] passes through the interior or boundary of the patch's polygon.
bool pierces(const Vec3& a, const Vec3& b, const PlanePatch& patch) {
  const double ha = plane_height(patch, a), hb = plane_height(patch, b);
  if ((ha > 0.0 && hb > 0.0) || (ha < 0.0 && hb < 0.0) || ha == hb) return false;
  return inside_patch(a + (ha / (ha - hb)) * (b - a), patch);
}

// Whether an edge of `i` pierces the polygon of `j`.
bool any_edge_pierces(const PlanePatch& i, const PlanePatch& j) {
  const std::size_t n = i.hull.size();
  for (std::size_t a = 0; a < n; ++a)
    if (pierces(i.hull[a], i.hull[(a + 1) % n], j)) return true;
  return false;
}

// An axis-aligned box; the squared gap between two boxes is a lower bound of the squared distance
// between anything inside them.
struct Box3 {
  Vec3 lo, hi;
};

Box3 box_of(const std::vector<Vec3>& points) {
  Box3 b{points.front(), points.front()};
  for (const Vec3& p : points) b.lo = b.lo.cwiseMin(p), b.hi = b.hi.cwiseMax(p);
  return b;
}

double gap2(const Box3& x, const Box3& y) { return (y.lo - x.hi).cwiseMax(x.lo - y.hi).cwiseMax(0.0).squaredNorm(); }

}  // namespace

double patch_distance(const PlanePatch& i, const PlanePatch& j) {
  // The closest pair has a point on an edge of i or of j: it is a corner against the other
  // polygon, two edges against each other, or an edge piercing the other polygon (distance 0).
  PGDVIO_ASSERT(!i.hull.empty() && !j.hull.empty());
  if (any_edge_pierces(i, j) || any_edge_pierces(j, i)) return 0.0;
  // Each corner once against the other polygon and each pair of edges once, skipping those whose
  // bounding boxes are farther apart than the best distance so far (the gap between the boxes is
  // a lower bound of their distance, so the minimum is the one over all of them). The corner
  // whose box gap is smallest goes first, for a tight bound early.
  const std::size_t ni = i.hull.size(), nj = j.hull.size();
  const Box3 bi = box_of(i.hull), bj = box_of(j.hull);
  // A margin far above rounding (m²-scale, on squared gaps): a candidate whose bound ties the best
  // is still measured.
  constexpr double kMargin = 1e-9;
  double best = std::numeric_limits<double>::infinity();
  const auto beats = [&](double g2) { return !(g2 > (best + kMargin) * (best + kMargin)); };
  std::size_t first = 0;
  double first_gap = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < ni; ++a) {
    const double g = gap2(Box3{i.hull[a], i.hull[a]}, bj);
    if (g < first_gap) first_gap = g, first = a;
  }
  best = point_patch_distance(i.hull[first], j);
  for (std::size_t a = 0; a < ni && best > 0.0; ++a)
    if (a != first && beats(gap2(Box3{i.hull[a], i.hull[a]}, bj))) best = std::min(best, point_patch_distance(i.hull[a], j));
  for (std::size_t b = 0; b < nj && best > 0.0; ++b)
    if (beats(gap2(Box3{j.hull[b], j.hull[b]}, bi))) best = std::min(best, point_patch_distance(j.hull[b], i));
  for (std::size_t a = 0; a < ni && best > 0.0; ++a) {
    const Vec3 &a0 = i.hull[a], &a1 = i.hull[(a + 1) % ni];
    const Box3 ea{a0.cwiseMin(a1), a0.cwiseMax(a1)};
    if (!beats(gap2(ea, bj))) continue;
    for (std::size_t b = 0; b < nj; ++b) {
      const Vec3 &b0 = j.hull[b], &b1 = j.hull[(b + 1) % nj];
      if (beats(gap2(ea, Box3{b0.cwiseMin(b1), b0.cwiseMax(b1)})))
        best = std::min(best, segment_segment_distance(a0, a1, b0, b1));
    }
  }
  return best;
}

PlanePatch moved_patch(const PlanePatch& p, const Mat3& R, const Vec3& t) {
  PlanePatch q = p;
  q.n = R * p.n;
  for (Vec3& x : q.hull) x = R * x + t;
  q.d = p.d + q.n.dot(t);
  if (q.d < 0.0) {
    q.n = -q.n;
    q.d = -q.d;
    std::reverse(q.hull.begin(), q.hull.end());
  }
  return q;
}

PlanePatch part_seen(const PlanePatch& j, const PlanePatch& view) {
  const PlaneBasis b = plane_basis(j.n);
  const std::vector<Vec2> part = convex_intersection_2d(project_to_plane(j.hull, b), project_to_plane(view.hull, b));
  PlanePatch out = j;
  out.hull.clear();
  // (u·p, v·p) are the 2D coordinates; the corner on the plane n·p = d is u x + v y + n d.
  // Counter-clockwise in (u, v) is counter-clockwise about n = u × v.
  for (const Vec2& q : part) out.hull.push_back(b.u * q.x() + b.v * q.y() + b.n * j.d);
  out.area = convex_area_2d(part);
  return out;
}

}  // namespace pgdvio
