#pragma once
// The tracker's tracks on a simulated sequence against the scene geometry (docs/robustness.md,
// the plain wall): each track's first pixel is cast into the scene from the true camera, and
// every later observation is compared with that surface point's projection. Shared by
// plain_wall_diag (`tracks`) and test_plain_wall_tracks.
#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <variant>

#include "pgdvio/core/so3.hpp"
#include "pgdvio/points/point_tracker.hpp"
#include "pgdvio/sim/simulation.hpp"
#include "pgdvio/sim/source.hpp"

namespace pgdvio::testing {

/// One observation of a track after its first, with what the truth says of it.
struct TrackedObservation {
  double t = 0.0;                 ///< capture time, s
  const PointObservation* ob = nullptr;
  Vec3 p_first_in_scene;          ///< the surface point the track started on, scene frame, m
  Vec2 drift_px;                  ///< observed − true pixel of that point (normalized × fx)
  Vec2 flow_px;                   ///< the point's true image motion since the first sighting
  double true_depth = 0.0;        ///< that point's depth now, m
};

/// Per frame: its time, the tracker's output, the true camera, and its continued observations.
using TrackFrameVisitor = std::function<void(double t, const FrameObservations&, const sim::CameraMotion&,
                                             const std::vector<TrackedObservation>&)>;

/// Runs the estimator's tracker (`options`; the true motion for its rolling-shutter and
/// depth-time compensation) over every frame of `simulation` and calls `visit` per frame.
inline void walk_tracks(const sim::Simulation& simulation, const TrackerOptions& options,
                        const TrackFrameVisitor& visit) {
  sim::SimulatedSource source(simulation);
  const SensorCalibration& calib = source.calibration();
  PointTracker tracker(calib.camera, options);
  const sim::SceneGeometry& geometry = simulation.geometry();
  std::map<FeatureId, std::pair<Vec3, Vec2>> first;  // surface point ({G}) and normalized coordinates
  std::size_t k = 0;
  while (auto ev = source.next()) {
    if (!std::holds_alternative<RgbdFrame>(*ev)) continue;
    const sim::CameraMotion cam = simulation.camera_at_frame(k);
    const double t = ns_to_seconds(simulation.frame_capture_time(k));
    ++k;
    FrameMotion motion;
    motion.omega_C = cam.w_C;
    motion.v_C = cam.R_CtoG.transpose() * cam.v_CinG;
    const FrameObservations obs = tracker.track(std::get<RgbdFrame>(*ev), &motion);
    std::vector<TrackedObservation> continued;
    for (const PointObservation& ob : obs.points) {
      const Vec3 ray = (cam.R_CtoG * Vec3(ob.uv_norm.x(), ob.uv_norm.y(), 1.0)).normalized();
      const auto hit = geometry.cast(cam.p_CinG, ray);
      if (!hit) continue;
      const auto [it, fresh] = first.emplace(ob.id, std::make_pair(hit->p, ob.uv_norm));
      if (fresh) continue;
      const Vec3 p_C = cam.R_CtoG.transpose() * (it->second.first - cam.p_CinG);
      if (p_C.z() < 0.05) continue;
      const Vec2 uv_true = p_C.head<2>() / p_C.z();
      continued.push_back({t, &ob, it->second.first + simulation.origin_shift(), calib.camera.fx * (ob.uv_norm - uv_true),
                           calib.camera.fx * (uv_true - it->second.second), p_C.z()});
    }
    visit(t, obs, cam, continued);
  }
}

}  // namespace pgdvio::testing
