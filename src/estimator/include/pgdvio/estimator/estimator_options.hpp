#pragma once
// Options of the estimator pipeline, loaded from the `estimator:` section of a config file.
#include <string>

#include "pgdvio/estimator/drift_stage.hpp"
#include "pgdvio/estimator/dynamic_initializer.hpp"
#include "pgdvio/estimator/health_monitor.hpp"
#include "pgdvio/imu/static_initializer.hpp"
#include "pgdvio/planes/plane_extractor.hpp"
#include "pgdvio/planes/plane_updater.hpp"
#include "pgdvio/points/point_tracker.hpp"
#include "pgdvio/points/point_updater.hpp"
#include "pgdvio/state/state.hpp"

namespace pgdvio {

struct EstimatorOptions {
  /// "points" (depth-fused points), "planes" (+ plane landmarks), "full" (+ drift suppression) or "mono"
  std::string mode = "points";
  int max_clones = 11;             ///< sliding-window size, clones
  double max_frame_wait = 0.1;     ///< longest a frame waits for IMU coverage before it is dropped, s
  double imu_only_warning = 1.0;   ///< warn when no visual update has come for this long, s
  StateOptions state;              ///< calibration estimated online, priors
  StaticInitOptions init;          ///< static initializer (still start)
  bool dynamic_init = true;        ///< when the start is not still, initialize from depth + IMU
  DynamicInitOptions init_dynamic; ///< moving-start initializer
  TrackerOptions tracker;          ///< point front end
  PointUpdaterOptions points;      ///< MSCKF / SLAM point updates and their triangulation
  PlaneExtractorOptions plane_extractor;  ///< AHC planes from the depth image (planes mode)
  PlaneUpdaterOptions planes;      ///< plane landmarks: association, updates, marginalization
  DriftSuppressionOptions drift;   ///< graph-based drift suppression (full mode, Sec. III-F)
  HealthOptions health;            ///< the filter's self-checks and when tracking counts as lost
  /// state.first_estimate_jacobians in mono mode. Without depth the scale of the map is itself
  /// nearly unobservable while the velocity is constant (a robot driving straight); the first
  /// estimates then disagree in scale with the current ones, and their Jacobians feed the filter
  /// false scale information: it drifts in scale and diverges on the corridor-loop (README).
  bool mono_first_estimate_jacobians = false;

  /// `points` fuses depth in triangulation (Sec. III-C); `mono` is the same filter without it.
  bool use_depth() const { return mode != "mono"; }
  /// `planes` and `full` add plane landmarks from the depth image (Sec. III-E).
  bool use_planes() const { return mode == "planes" || mode == "full"; }
  /// `full` adds the graph-based drift suppression on the plane map (Sec. III-F).
  bool use_drift() const { return mode == "full"; }

  template <class V>
  void visit(V& v) {
    v("mode", mode, "points | planes | full | mono (planes: + plane landmarks; full: + drift suppression; mono: no depth)");
    v("max_clones", max_clones, "sliding-window size, clones");
    v("max_frame_wait", max_frame_wait, "longest a frame waits for IMU coverage, s");
    v("imu_only_warning", imu_only_warning, "warn when no visual update has come for this long, s");
    v.section("state", state);
    v.section("init", init);
    v("dynamic_init", dynamic_init, "initialize a moving start from depth + IMU");
    v.section("init_dynamic", init_dynamic);
    v.section("tracker", tracker);
    v.section("points", points);
    v.section("plane_extractor", plane_extractor);
    v.section("planes", planes);
    v.section("drift", drift);
    v.section("health", health);
    v("mono_first_estimate_jacobians", mono_first_estimate_jacobians,
      "first-estimate Jacobians in mono mode (state.first_estimate_jacobians applies otherwise)");
  }
};

}  // namespace pgdvio
