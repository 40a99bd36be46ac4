#pragma once
// The curved-surface check (not in the paper; docs/drift.md, step 0): plane fits to a curved
// surface are left out of both graphs before the unary check.
//
// A plane extractor with a depth-dependent tolerance fits a plane to the visible part of a
// cylinder (at 3 m the tolerance is 2 cm, the bulge of a 0.35 m chord of a 0.25 m cylinder 7 cm
// at the middle but 2 cm rms). Each fit faces the viewpoint it was made from, so a curved surface
// leaves a fan of landmarks: patches in one place, on one surface, whose normals differ by the
// change of view. Two distinct flat surfaces cannot do that: patches that cross each other at an
// angle θ and lie over each other are the same surface seen at two tangents. A patch is a facet
// when another patch of the same map
//   - is at an angle θ with δ_min ≤ θ ≤ δ_max (above the fit's noise, so two landmarks of one
//     flat plane are not facets; below a corner, where patches meet edge to edge),
//   - touches or crosses it (3D distance ≤ `facet_max_distance`), and
//   - overlaps it: the part of its projection onto the other's plane that lies on the other's
//     hull covers at least `facet_min_overlap` of the smaller of the two.
// Facets match the older fits of the same surface well (a fan against an older fan), but their
// normals follow the viewpoint, and aligning them turns the pose by the change of view.
#include <vector>

#include "pgdvio/drift/drift_detector_options.hpp"
#include "pgdvio/drift/plane_patch.hpp"

namespace pgdvio {

/// Whether patches `a` and `b` are two tangents of one curved surface (the conditions above).
bool facets_of_one_surface(const PlanePatch& a, const PlanePatch& b, const DriftDetectorOptions& options);

/// For each patch: true when it is a facet of a curved surface with another of `patches`: of a
/// pair that facets_of_one_surface() finds, the smaller, and the larger when its area is at most
/// `facet_area_ratio` times the smaller's.
std::vector<bool> curved_facets(const std::vector<PlanePatch>& patches, const DriftDetectorOptions& options);

}  // namespace pgdvio
