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

#include <algorithm>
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
// degenerate goes through the convex hull, which reduces it to its segment or point.
BPolygon convex_polygon(const std::vector<Vec2>& corners) {
  const double a = corners.size() >= 3 ? signed_area(corners) : 0.0;
  if (std::abs(a) < kDegenerateArea) return hull_polygon(corners);
  BPolygon poly;
  auto& ring = poly.outer();
  ring.reserve(corners.size() + 1);
  if (a > 0) {
    for (const Vec2& p : corners) ring.emplace_back(p.x(), p.y());
  } else {
    for (auto it = corners.rbegin(); it != corners.rend(); ++it) ring.emplace_back(it->x(), it->y());
  }
  ring.push_back(ring.front());
  return poly;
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
  const BPolygon pa = convex_polygon(a), pb = convex_polygon(b);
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
  const BPolygon pa = convex_polygon(a), pb = convex_polygon(b);
  const auto& ra = pa.outer();
  const auto& rb = pb.outer();
  if (bg::covered_by(ra.front(), pb) || bg::covered_by(rb.front(), pa)) return 0.0;
  using BSegment = bg::model::segment<BPoint>;
  const auto edges = [](const auto& ring) {
    std::vector<BSegment> e;
    for (std::size_t k = 0; k + 1 < ring.size(); ++k) e.emplace_back(ring[k], ring[k + 1]);
    if (e.empty()) e.emplace_back(ring.front(), ring.front());  // a single point
    return e;
  };
  double best = std::numeric_limits<double>::infinity();
  for (const BSegment& ea : edges(ra))
    for (const BSegment& eb : edges(rb)) best = std::min(best, bg::distance(ea, eb));
  return best;
}

}  // namespace pgdvio
