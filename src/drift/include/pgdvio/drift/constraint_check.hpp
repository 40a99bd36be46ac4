#pragma once
// The constraint check of the drift detector: the matched planes must fix two of the three
// directions in which a ghost shows a drift, the yaw about gravity and the translation across it.
// The de-drift update moves the current estimate by a yaw and a translation (de_drift_update.hpp)
// and leaves alone what the planes do not fix (the same floor, 0.05). A corridor's walls fix the
// yaw and the translation across them but nothing along them; that is what a corridor revisit
// shows, and the update then corrects those two. Planes that fix at most one direction (a set of
// floors and table tops fixes none of the three) are turned away. The height is not required: the
// floor, seen in nearly every frame, is tracked as one landmark and holds it, so a ghost is
// typically made of vertical faces only (tests/estimator/test_drift_stage.cpp,
// TheDetectorFindsTheGhostRoom).
#include <vector>

#include "pgdvio/core/so3.hpp"
#include "pgdvio/drift/plane_patch.hpp"

namespace pgdvio {

/// The eigenvalues, ascending, of the information on the yaw and the translation across gravity
/// from these planes: the 4×4 Σ JᵀJ with J = [a × Π / lever, n nᵀ] per plane (Π = n d,
/// a = up_G, lever = the rms |a × Π|), the normal matrix the de-drift alignment solves at the
/// identity, restricted to (ψ, t ⊥ a). Unitless (the yaw column in metres of lever arm), a sum of
/// squared direction cosines: 1 is one plane facing a direction, sin² 13° = 0.05 is one plane
/// within 77° of it.
/// The check uses the middle one: two directions fixed.
Vec3 correction_information(const std::vector<const PlanePatch*>& planes, const Vec3& up_G);

}  // namespace pgdvio
