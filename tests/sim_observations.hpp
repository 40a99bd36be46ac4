#pragma once
// Shared by the filter tests that run on the simulator's feature-level measurements: a
// FeatureFrame as the point tracker would deliver it.
#include "pgdvio/points/point_tracker.hpp"
#include "pgdvio/sim/features.hpp"

namespace pgdvio::testing {

/// Every measured point of `f` with its pixel, its undistorted coordinates through `camera` and,
/// if `with_depth`, its depth (0 = none).
inline FrameObservations observations_of(const sim::FeatureFrame& f, const CameraModel& camera, bool with_depth = true) {
  FrameObservations obs;
  obs.t = f.t;
  for (const sim::PointMeasurement& m : f.points)
    obs.points.push_back({static_cast<FeatureId>(m.id), m.pixel, camera.undistort(m.pixel), with_depth ? m.depth : 0.0});
  return obs;
}

}  // namespace pgdvio::testing
