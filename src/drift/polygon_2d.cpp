#include "pgdvio/drift/polygon_2d.hpp"

// Boost.Geometry's rescaling of coordinates to integers for robust overlays costs most of an
// intersection of two small convex polygons; the polygons here are convex, small and in metres.
#define BOOST_GEOMETRY_NO_ROBUSTNESS
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/box.hpp>
#include <boost/geometry/geometries/segment.hpp>
#include <boost/geometry/geometries/multi_point.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <boost/container/small_vector.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "pgdvio/core/assert.hpp"

namespace pgdvio {
namespace {

namespace bg = boost::geometry;
using BPoint = bg::model::d2::point_xy<double>;
using BPolygon = bg::model::polygon<BPoint, /*clockwise=*/false, /*closed=*/true>;
using BMultiPolygon = bg::model::multi_polygon<BPolygon>;
using BMultiPoint = bg::model::multi_point<BPoint>;
using BBox = bg::model::box<BPoint>;

// Below this area (m²) a hull is a segment or a point: Boost's polygon algorithms need a valid
// (non-degenerate) ring.
constexpr double kDegenerateArea = 1e-12;

BPolygon hull_polygon(const std::vector<Vec2>& points) {
  BMultiPoint mp;
  for (const Vec2& p : points) bg::append(mp, BPoint(p.x(), p.y()));
  BPolygon hull;
  bg::convex_hull(mp, hull);
  return hull;
}

double signed_area(const std::vector<Vec2>& v) {
  double a = 0.0;
  for (std::size_t k = 0, n = v.size(); k < n; ++k) {
    const Vec2& p = v[k];
    const Vec2& q = v[(k + 1) % n];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

// The polygon of corners that are already a convex polygon in order (a patch's hull and its
// orthogonal projections are), oriented for Boost without a hull computation; anything
// degenerate goes through the convex hull, which reduces it to its segment or point. Written into
// `poly`, whose storage is reused.
void fill_convex_polygon(const std::vector<Vec2>& corners, BPolygon& poly) {
  const double a = corners.size() >= 3 ? signed_area(corners) : 0.0;
  if (std::abs(a) < kDegenerateArea) {
    poly = hull_polygon(corners);
    return;
  }
  poly.inners().clear();
  auto& ring = poly.outer();
  ring.clear();
  ring.reserve(corners.size() + 1);
  if (a > 0) {
    for (const Vec2& p : corners) ring.emplace_back(p.x(), p.y());
  } else {
    for (auto it = corners.rbegin(); it != corners.rend(); ++it) ring.emplace_back(it->x(), it->y());
  }
  ring.push_back(ring.front());
}

// Two polygons of this thread for the operations below, so that their storage is reused across
// calls (the polygons here have a few corners, and their allocation cost as much as a distance).
struct Scratch {
  BPolygon a, b;
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

}  // namespace

std::vector<Vec2> convex_hull_2d(const std::vector<Vec2>& points) {
  PGDVIO_ASSERT(!points.empty());
  const BPolygon hull = hull_polygon(points);
  std::vector<Vec2> out;
  for (const BPoint& p : hull.outer()) out.emplace_back(p.x(), p.y());
  // Boost closes the ring; a degenerate hull may repeat a corner as well.
  while (out.size() > 1 && (out.back() - out.front()).norm() == 0.0) out.pop_back();
  return out;
}

double convex_area_2d(const std::vector<Vec2>& points) {
  if (points.size() < 3) return 0.0;
  return std::abs(bg::area(hull_polygon(points)));
}

namespace {
// The overlay of two convex polygons: empty when either is degenerate or their boxes are apart.
BMultiPolygon convex_overlay(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  BMultiPolygon out;
  if (a.size() < 3 || b.size() < 3) return out;
  BPolygon &pa = scratch().a, &pb = scratch().b;
  fill_convex_polygon(a, pa);
  fill_convex_polygon(b, pb);
  if (std::abs(bg::area(pa)) < kDegenerateArea || std::abs(bg::area(pb)) < kDegenerateArea) return out;
  if (bg::disjoint(bg::return_envelope<BBox>(pa), bg::return_envelope<BBox>(pb))) return out;
  bg::intersection(pa, pb, out);
  return out;
}
}  // namespace

double convex_intersection_area_2d(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  return std::abs(bg::area(convex_overlay(a, b)));
}

std::vector<Vec2> convex_intersection_2d(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  const BMultiPolygon m = convex_overlay(a, b);
  std::vector<Vec2> out;
  // Two convex polygons meet in one convex polygon (or in nothing with an area).
  if (m.empty() || std::abs(bg::area(m.front())) < kDegenerateArea) return out;
  for (const BPoint& p : m.front().outer()) out.emplace_back(p.x(), p.y());
  while (out.size() > 1 && (out.back() - out.front()).norm() == 0.0) out.pop_back();
  if (signed_area(out) < 0.0) std::reverse(out.begin(), out.end());
  return out;
}

double convex_distance_2d(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  PGDVIO_ASSERT(!a.empty() && !b.empty());
  // Between convex polygons the distance is 0 when one holds a corner of the other, and
  // otherwise that of the closest pair of edges (0 when edges cross). Boost's own polygon-polygon
  // distance builds an R-tree of segments first, most of the cost for polygons of a few corners.
  BPolygon &pa = scratch().a, &pb = scratch().b;
  fill_convex_polygon(a, pa);
  fill_convex_polygon(b, pb);
  const auto& ra = pa.outer();
  const auto& rb = pb.outer();
  if (bg::covered_by(ra.front(), pb) || bg::covered_by(rb.front(), pa)) return 0.0;
  // The edges (k, k + 1) of the closed rings; a single point is the edge (0, 0).
  const std::size_t na = std::max<std::size_t>(ra.size(), 2) - 1, nb = std::max<std::size_t>(rb.size(), 2) - 1;
  const auto edge = [](const auto& ring, std::size_t k) {
    return bg::model::referring_segment<const BPoint>(ring[k], ring[std::min(k + 1, ring.size() - 1)]);
  };
  // The bounding boxes of the edges; the squared gap between two boxes is a lower bound of the
  // squared distance between their edges.
  struct Box {
    double x0, x1, y0, y1;
  };
  const auto boxes = [](const auto& ring, std::size_t n, boost::container::small_vector<Box, 16>& out) {
    for (std::size_t k = 0; k < n; ++k) {
      const BPoint &p = ring[k], &q = ring[std::min(k + 1, ring.size() - 1)];
      out.push_back({std::min(p.x(), q.x()), std::max(p.x(), q.x()), std::min(p.y(), q.y()), std::max(p.y(), q.y())});
    }
  };
  boost::container::small_vector<Box, 16> ba, bb;
  boxes(ra, na, ba);
  boxes(rb, nb, bb);
  boost::container::small_vector<double, 64> gap2(na * nb);
  std::size_t first = 0;
  for (std::size_t ka = 0; ka < na; ++ka)
    for (std::size_t kb = 0; kb < nb; ++kb) {
      const Box &e = ba[ka], &f = bb[kb];
      const double dx = std::max({0.0, f.x0 - e.x1, e.x0 - f.x1}), dy = std::max({0.0, f.y0 - e.y1, e.y0 - f.y1});
      double& g = gap2[ka * nb + kb];
      g = dx * dx + dy * dy;
      if (g < gap2[first]) first = ka * nb + kb;
    }
  // The pair whose boxes are closest first, then every other pair unless its boxes are farther
  // apart than the best distance so far: the minimum is the one over all pairs. The margin (m),
  // far above rounding, measures a pair whose bound ties the best.
  double best = bg::distance(edge(ra, first / nb), edge(rb, first % nb));
  constexpr double kMargin = 1e-9;
  for (std::size_t k = 0; k < na * nb && best > 0.0; ++k) {
    if (k == first || gap2[k] > (best + kMargin) * (best + kMargin)) continue;
    best = std::min(best, bg::distance(edge(ra, k / nb), edge(rb, k % nb)));
  }
  return best;
}

DistanceBounds convex_distance_bounds_2d(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  PGDVIO_ASSERT(!a.empty() && !b.empty());
  // The separating axes: the normals of both polygons' edges. `edge` keeps the edge of the widest
  // gap, `of_a` whether it is an edge of a.
  double gap = -std::numeric_limits<double>::infinity();
  std::size_t edge = 0;
  bool of_a = true;
  const auto along = [&](const std::vector<Vec2>& p, bool p_is_a) {
    for (std::size_t k = 0, n = p.size(); k < n && n > 1; ++k) {
      const Vec2 e = p[(k + 1) % n] - p[k];
      const double len = e.norm();
      if (len == 0.0) continue;
      const Vec2 u(-e.y() / len, e.x() / len);
      double lo_a = std::numeric_limits<double>::infinity(), hi_a = -lo_a, lo_b = lo_a, hi_b = -lo_a;
      for (const Vec2& q : a) lo_a = std::min(lo_a, u.dot(q)), hi_a = std::max(hi_a, u.dot(q));
      for (const Vec2& q : b) lo_b = std::min(lo_b, u.dot(q)), hi_b = std::max(hi_b, u.dot(q));
      const double g = std::max(lo_b - hi_a, lo_a - hi_b);
      if (g > gap) gap = g, edge = k, of_a = p_is_a;
    }
  };
  along(a, true);
  along(b, false);
  DistanceBounds out;
  out.lower = std::max(gap, 0.0);
  out.upper = std::numeric_limits<double>::infinity();
  if (gap > 0.0) {
    // Apart: the distance is at most that of any corner of one to any edge of the other; with
    // the separating edge it is the distance itself when the closest pair is a corner against
    // that edge.
    const std::vector<Vec2>& p = of_a ? a : b;
    const std::vector<Vec2>& q = of_a ? b : a;
    const BPoint e0(p[edge].x(), p[edge].y()), e1(p[(edge + 1) % p.size()].x(), p[(edge + 1) % p.size()].y());
    const bg::model::referring_segment<const BPoint> seg(e0, e1);
    for (const Vec2& c : q) out.upper = std::min(out.upper, bg::distance(BPoint(c.x(), c.y()), seg));
  } else if ((a.size() >= 3 && std::abs(signed_area(a)) >= kDegenerateArea) ||
             (b.size() >= 3 && std::abs(signed_area(b)) >= kDegenerateArea)) {
    out.upper = 0.0;  // no separating axis, and the axes are complete: they meet
  }
  return out;
}

}  // namespace pgdvio
