#pragma once
// The overlap check of Algorithm 1: the matched local planes (set A) and the matched global planes
// (set M) are projected onto the ground, the plane perpendicular to gravity; each set's footprint
// is the convex hull of its projected hull corners (walls project to segments, so the hull of the
// union is what gives a room its floor area). With o_AM the area of the footprints' intersection
// and a_A, a_M their areas, the configurations overlap by o_AM / (a_A + a_M − o_AM).
//
// Departure (docs/drift.md, step 6): M's footprint counts only where the current view looks, the
// footprint of every local plane (`view`). A local plane is the plane as seen in its latest frame,
// a map plane the outline of every frame that saw it: in a corridor the matched walls' outlines
// run on for tens of metres past the view, and against them the IoU is a view's length over an
// outline's, whatever the drift. Inside the view, a map configuration that is the local one
// covers what the local planes cover; one that only resembles it (a cabinet's faces against a
// room's ceiling and walls) covers the rest of the view as well.
#include <vector>

#include "pgdvio/drift/plane_patch.hpp"

namespace pgdvio {

struct GroundOverlap {
  double o_AM = 0.0;  ///< area of the intersection of the footprints, m²
  double a_A = 0.0;   ///< area of A's footprint, m²
  double a_M = 0.0;   ///< area of M's footprint inside the view's, m²
  /// o_AM / (a_A + a_M − o_AM); 0 when both footprints are degenerate.
  double ratio() const {
    const double u = a_A + a_M - o_AM;
    return u > 0.0 ? o_AM / u : 0.0;
  }
};

/// The footprints of `A` and `M` on the plane perpendicular to `up_G` (unit, against gravity), M's
/// clipped to the footprint of `view` (the local planes seen now; A among them, so clipping M
/// leaves o_AM as it is and can only shrink a_M).
GroundOverlap ground_overlap(const std::vector<const PlanePatch*>& A, const std::vector<const PlanePatch*>& M,
                             const std::vector<const PlanePatch*>& view, const Vec3& up_G);

}  // namespace pgdvio
