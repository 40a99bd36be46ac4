#pragma once
// The drift-suppression stage of `full` mode (Sec. III-F), after the plane updates of a frame:
// every `every_frames` frames the plane stage's local map (planes observed in the last
// `local_frames` frames, as seen in their latest frame) is matched against its global map (every
// other plane, marginalized ones included, with their accumulated outlines); an accepted detection
// is applied by the de-drift update (pgdvio/drift/de_drift_update.hpp) and its ghosts are merged
// into their references (PlaneUpdater::merge).
//
//   DriftStage drift(options.drift, detect);
//   if (drift.run(state, plane_updater, t_frame)) ... drift.log().detections.back() ...
#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include "pgdvio/core/plane_map.hpp"
#include "pgdvio/core/time.hpp"
#include "pgdvio/drift/de_drift_update.hpp"
#include "pgdvio/drift/drift_detector.hpp"
#include "pgdvio/estimator/timing_stats.hpp"
#include "pgdvio/planes/plane_updater.hpp"
#include "pgdvio/state/state.hpp"

namespace pgdvio {

struct DriftSuppressionOptions {
  int local_frames = 10;     ///< the local map: planes observed in this many latest frames (Sec. III-F), frames
  /// Detection runs on every this many frames, frames. The local map changes little from one frame
  /// to the next (it spans `local_frames`), and one detection corrects the drift it finds.
  int every_frames = 5;
  /// The global map: planes unseen for at least this many frames (≥ `local_frames`), frames. A
  /// plane seen a moment ago carries no drift worth correcting, and matching it only adds false
  /// matches: fits to the facets of a curved surface, whose normals turn with the viewpoint, or a
  /// duplicate started while the first landmark was still tracked. The paper's global map is
  /// every plane outside the local one (`revisit_frames` = `local_frames`).
  int revisit_frames = 90;
  /// Planes whose observed normals spread more than this are in neither map, degrees
  /// (MapPlane::normal_spread_deg). They are fits to curved surfaces: a cylinder's facets match
  /// their older fits well, but their normals point at the viewpoint, and aligning them turns the
  /// pose by the change of view (1.4° on twin-rooms at 136 s).
  double max_normal_spread_deg = 2.0;
  /// Duplicates: two landmarks in the state, both observed in the last `revisit_frames` frames,
  /// whose latest views overlap on one plane (normals within `duplicate_angle_deg`, offsets within
  /// `duplicate_distance` where they are seen, and Π_a − Π_b within the χ² gate `duplicate_chi2`
  /// of its joint covariance) are one plane entered twice: a plane update that failed the association gate
  /// while the pose drifted starts a second landmark beside the first. The detector never sees
  /// them (neither is in the global map). They are fused by the update Π_a − Π_b = 0 (σ
  /// `duplicate_sigma` per axis), which moves the pose by what the two disagree on, and the newer
  /// is merged into the older. `merge_duplicates` false: left alone.
  bool merge_duplicates = true;
  double duplicate_angle_deg = 10.0;  ///< degrees (the plane stage's association gate)
  double duplicate_distance = 0.3;    ///< the offsets' gap and the gap between the views, m
  /// The offsets' gap that `duplicate_distance` bounds: true, the planes' distance apart at each
  /// view (plane_gap_at at the mean of its corners, the larger); false, |d_a − d_b| about the
  /// origin of {G}, which grows by |x|·sin of the normals' angle away from it.
  bool duplicate_distance_at_patches = false;
  double duplicate_chi2 = 16.27;      ///< χ²(3) at 99.9 %
  double duplicate_sigma = 0.02;      ///< m per axis, as drift.update.sigma
  /// Algorithm 1's checks and the graph matcher; its `min_local_planes` (the paper's 3) is the
  /// local map's minimum.
  DriftDetectorOptions detector;
  DeDriftOptions update;     ///< the de-drift update

  template <class V>
  void visit(V& v) {
    v("local_frames", local_frames, "local map: planes observed in this many latest frames");
    v("every_frames", every_frames, "drift detection runs on every this many frames");
    v("revisit_frames", revisit_frames, "global map: planes unseen for at least this many frames");
    v("max_normal_spread_deg", max_normal_spread_deg, "planes whose observed normals spread more are in neither map, deg");
    v("merge_duplicates", merge_duplicates, "fuse two landmarks of one plane that are both seen recently");
    v("duplicate_angle_deg", duplicate_angle_deg, "duplicates: largest angle between the normals, deg");
    v("duplicate_distance", duplicate_distance, "duplicates: largest offset difference and gap between the views, m");
    v("duplicate_distance_at_patches", duplicate_distance_at_patches, "duplicates: offsets compared at the views (false: about the origin of {G})");
    v("duplicate_chi2", duplicate_chi2, "duplicates: chi^2 gate (3 dof) of the difference of the two planes");
    v("duplicate_sigma", duplicate_sigma, "duplicates: sigma per axis of the fusing update, m");
    v.section("detector", detector);
    v.section("update", update);
  }
};

/// Algorithm 1 as the stage calls it (DriftDetector::detect, or a stand-in in tests).
using DriftDetectFn = std::function<std::optional<DriftDetection>(
    const std::vector<PlanePatch>& local, const std::vector<PlanePatch>& global, const Vec3& up_G,
    DriftCheckCounts* counts)>;

/// One applied detection, for the summary.
struct DriftRecord {
  Timestamp t = 0;                          ///< frame time, ns
  std::vector<std::pair<long, long>> pairs; ///< (local/drifting id, global/reference id), applied
  double translation_m = 0.0;               ///< how far the current pose moved, m
  double rotation_deg = 0.0;                ///< how far it turned, degrees
};

struct DriftLog {
  std::vector<DriftRecord> detections;
  DriftCheckCounts checks;   ///< what Algorithm 1 turned away
  long pairs_unusable = 0;   ///< detected pairs that were not a local landmark and a global plane
  long gated = 0;            ///< detections the de-drift update's gate refused (DeDriftOptions)
  /// Detections the correction gate refused (DeDriftOptions::correction_confidence): frame time,
  /// ns, and the correction's cᵀ (κ C)⁻¹ c
  std::vector<std::pair<Timestamp, double>> correction_gated;
  long duplicates_merged = 0;  ///< landmark pairs fused as one plane entered twice (merge_duplicates)
  long curved_planes = 0;    ///< local planes left out as curved (max_normal_spread_deg), summed over attempts
  TimingHistogram ms;        ///< wall time of the stage on the frames it ran (its cadence), ms
};

/// A plane of the map as a patch of the matcher: the hull oriented counter-clockwise about n, its
/// area from the hull.
PlanePatch to_patch(const MapPlane& m);

class DriftStage {
 public:
  /// `detect` empty: the stage never runs (no detector).
  DriftStage(const DriftSuppressionOptions& options, DriftDetectFn detect);
  /// After the plane updates of the frame at `t`: true when a detection was applied.
  bool run(State& state, PlaneUpdater& planes, Timestamp t);
  const DriftLog& log() const { return log_; }
  bool has_detector() const { return static_cast<bool>(detect_); }

 private:
  bool detect_and_update(State& state, PlaneUpdater& planes, Timestamp t);
  /// Fuses duplicate landmarks (DriftSuppressionOptions::merge_duplicates); returns how many.
  int merge_duplicates(State& state, PlaneUpdater& planes);

  DriftSuppressionOptions options_;
  DriftDetectFn detect_;
  long frame_ = 0;
  DriftLog log_;
};

}  // namespace pgdvio
