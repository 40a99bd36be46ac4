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

}  // namespace pgdvio
