#pragma once
// Convex polygons in a plane's 2D coordinates, for the patch relations (Sec. III-F) and the
// overlap check of Algorithm 1. Clipping, areas and distances are Boost.Geometry's; this header
// keeps Boost out of the interface. A region whose points are collinear (a wall seen edge-on
// after projection) is kept as the segment it is, so its distances stay meaningful.
#include <vector>

#include "pgdvio/core/so3.hpp"

namespace pgdvio {

/// Convex hull of `points`, counter-clockwise, not closed (the first corner is not repeated).
/// Collinear input gives its two extreme points; a single point gives itself.
std::vector<Vec2> convex_hull_2d(const std::vector<Vec2>& points);

/// Area of the convex hull of `points`, m².
double convex_area_2d(const std::vector<Vec2>& points);

/// Area of the intersection of the convex polygons `a` and `b` (corners in order, either
/// orientation), m²; 0 when either is degenerate.
double convex_intersection_area_2d(const std::vector<Vec2>& a, const std::vector<Vec2>& b);

/// The intersection of the convex polygons `a` and `b` (corners in order, either orientation),
/// counter-clockwise, not closed; empty when they do not overlap or either is degenerate.
std::vector<Vec2> convex_intersection_2d(const std::vector<Vec2>& a, const std::vector<Vec2>& b);

/// Minimum distance between the convex polygons `a` and `b` (corners in order, either
/// orientation; degenerate ones as their segment or point), 0 when they touch or overlap, m.
double convex_distance_2d(const std::vector<Vec2>& a, const std::vector<Vec2>& b);
/// Bounds of convex_distance_2d(a, b), cheap (no clipping), m. `lower` is the largest gap between
/// the two polygons' projections onto a normal of one of their edges (a projection shortens every
/// distance). When that gap is positive, `upper` is the distance of the other polygon's nearest
/// corner to that edge (a distance between points of the two), equal to `lower` when the closest
/// pair is a corner against an edge. When no edge normal separates them and one of the two has
/// an area, they meet and `upper` is 0: two convex polygons apart are split by a line along an
/// edge of their Minkowski difference, whose edges are theirs. Else `upper` is +∞. Only for
/// deciding when the exact distance is not needed: both are off by rounding.
struct DistanceBounds {
  double lower = 0.0, upper = 0.0;
};
DistanceBounds convex_distance_bounds_2d(const std::vector<Vec2>& a, const std::vector<Vec2>& b);

}  // namespace pgdvio
