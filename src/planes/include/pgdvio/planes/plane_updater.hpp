#pragma once
// Plane landmarks in the filter (Sec. III-E): planes extracted from the depth image of the newest
// clone are associated with the state's planes by the angle between their normals and how far
// apart the two planes are where the observed patch lies (plane_gap_at), and update the state
// directly with the closest-point measurement (Eq. 15). A plane the state does not hold yet is a
// candidate until it has been seen in `min_observations` frames of the window; then all those
// observations initialize it as a landmark (planes are always SLAM features, never MSCKF ones). Planes lost for more than
// `marginalize_after_frames` frames are marginalized if they were small or seen in few frames
// (a spurious plane, e.g. a tilted fragment at the end of the depth range, can report a large
// area once); large, long-tracked planes stay as permanent landmarks.
//
//   PlaneUpdater planes(options);
//   PlaneUpdateStats s = planes.update(state, extractor.extract(depth), t_newest_clone);
#include <map>
#include <optional>
#include <vector>

#include "pgdvio/core/plane_map.hpp"
#include "pgdvio/planes/plane_extractor.hpp"
#include "pgdvio/state/state.hpp"

namespace pgdvio {

struct PlaneUpdaterOptions {
  double max_normal_angle_deg = 10.0;  ///< association: normals in {G} within this angle, degrees
  double max_distance = 0.15;          ///< association: the planes' gap within this, m
  /// The gap that `max_distance` bounds: true, the two planes' distance apart at the observed
  /// patch (plane_gap_at, at the extractor's centroid of the patch, moved to {G} with the clone's
  /// estimate); false, the difference of their distances from the origin of {G}, |d − d'|. The
  /// latter grows with the distance from that origin: a normal 1° off moves d by |p|·0.017, 0.5 m
  /// at 30 m from where the run began, and the same wall is entered again and again.
  bool distance_at_patch = false;
  /// Landmarks not updated in more than this many frames take no association: a plane seen again
  /// after that starts a new landmark, left to the drift stage to match with the old one (its
  /// global map holds the landmarks unseen for `drift.revisit_frames`). 0: no limit.
  int max_unseen_frames = 0;
  double min_area = 0.2;               ///< observations of a smaller area are not used, m²
  /// Added in quadrature to every axis of Π's σ, m. The extractor's σ, from thousands of points
  /// with independent noise, is far below the error of a plane fitted to a partial view of a
  /// noisy, quantized surface: on 40 s of the office scene a floor of 0.01 m had 15 % of the
  /// associated planes rejected by the gate and 0.0122 m ATE, 0.03 m 0.0076 m, 0.05 m 0.0074 m.
  double sigma_floor = 0.05;
  double sigma_scale = 1.0;            ///< multiplies the extractor's σ of Π, unitless
  double chi2_confidence = 0.95;       ///< chi² gate quantile of an update, probability
  int min_observations = 3;            ///< frames a candidate is seen in before it joins the state
  int max_planes = 40;                 ///< plane landmarks in the state at most, count
  int marginalize_after_frames = 200;  ///< lost this many frames and small: marginalized, frames
  double permanent_area = 2.0;         ///< planes seen this large once and ...
  int permanent_observations = 30;     ///< ... in this many frames are never marginalized, frames

  template <class V>
  void visit(V& v) {
    v("max_normal_angle_deg", max_normal_angle_deg, "association: angle between normals in {G}, degrees");
    v("max_distance", max_distance, "association: largest gap between the two planes, m");
    v("distance_at_patch", distance_at_patch, "association gap at the observed patch (false: |d - d'| about the origin of {G})");
    v("max_unseen_frames", max_unseen_frames, "landmarks unseen for more frames than this take no association (0: no limit)");
    v("min_area", min_area, "smaller plane observations are not used, m^2");
    v("sigma_floor", sigma_floor, "added in quadrature to each axis of the plane's sigma, m");
    v("sigma_scale", sigma_scale, "multiplies the extractor's plane sigma");
    v("chi2_confidence", chi2_confidence, "chi^2 gate quantile of a plane update");
    v("min_observations", min_observations, "frames a new plane is seen in before it joins the state");
    v("max_planes", max_planes, "plane landmarks in the state at most");
    v("marginalize_after_frames", marginalize_after_frames, "small planes lost this many frames are marginalized");
    v("permanent_area", permanent_area, "planes once seen this large (and long) stay in the state, m^2");
    v("permanent_observations", permanent_observations, "planes seen in this many frames (and large) stay in the state");
  }
};

struct PlaneUpdateStats {
  int observations = 0;  ///< planes extracted in the frame
  int too_small = 0;     ///< below min_area
  int degenerate = 0;    ///< no closest-point form in {G} (through its origin)
  int coplanar = 0;      ///< a second patch of a plane already observed in this frame (unused)
  int associated = 0;    ///< matched to a plane of the state
  int updated = 0;       ///< of those, passed the chi² gate and updated the state
  int rejected = 0;      ///< matched but failed the gate
  int candidates = 0;    ///< candidates after this frame
  int added = 0;         ///< candidates that joined the state
  int add_failed = 0;    ///< initializations refused (gate or rank)
  int marginalized = 0;  ///< planes removed as small and long unseen
  int merged = 0;        ///< ghosts merged into an older landmark and marginalized (drift suppression)
};

/// How far apart planes ^G Π_a and ^G Π_b (closest-point form, n·y = d on the plane) are at point
/// `x` of {G}, m: the difference of x's signed distances from them, |(n_a·x − d_a) − (n_b·x − d_b)|,
/// which is |d − d'| with the origin moved to x. For x on plane a it is x's distance to plane b;
/// for x the origin of {G}, |d_a − d_b|. Where both are seen it does not grow with the distance
/// from the origin, as |d_a − d_b| does (by |x|·sin of the angle between the normals).
double plane_gap_at(const Vec3& Pi_a, const Vec3& Pi_b, const Vec3& x);

class PlaneUpdater {
 public:
  explicit PlaneUpdater(const PlaneUpdaterOptions& options);

  /// Uses the planes extracted from the depth image of the clone with key `t_clone` (which must
  /// be in the state): updates, new landmarks, marginalization of old small planes.
  PlaneUpdateStats update(State& state, const std::vector<PlaneObservation>& planes, Timestamp t_clone);

  /// Every plane landmark so far: those in `state` with their current estimate, the marginalized
  /// ones with their last.
  std::vector<MapPlane> plane_map(const State& state) const;

  /// The covariance an extracted plane's ^C Π enters the filter with: the extractor's
  /// (Cramér-Rao over its points) × sigma_scale², plus sigma_floor² on every axis, m².
  Mat3 measurement_covariance(const PlaneObservation& p) const;

  // ---- Drift suppression (Sec. III-F) ----------------------------------------------------------
  /// The local map: every plane landmark in the state observed in the last `frames` frames, as its
  /// nearest observation: that frame's plane and hull moved to {G} with the clone's current
  /// estimate (with the estimate of then once the clone has left the window), not the outline.
  std::vector<MapPlane> local_map(const State& state, int frames) const;
  /// The global map: every plane landmark not observed in the last `frames` frames, in the state
  /// or marginalized, with its accumulated outline. Merged planes are in neither map. With
  /// `frames` above the local map's, the planes seen in between are in neither.
  std::vector<MapPlane> global_map(const State& state, int frames) const;
  /// Drift suppression found landmark `drifting` (in the state) to be a ghost of `reference`. A
  /// reference in the state absorbs it: the ghost takes no more observations and is marginalized
  /// at the next update, its outline joining the reference's. A marginalized reference is taken
  /// over by the ghost (its outline joins the ghost's), so it is matched only once. Either way
  /// the map then lists one plane, the other with `merged_into`.
  void merge(long drifting, long reference);

  /// The plane of `planes_G` (id → ^G Π) within both association gates of an observation Pi_G
  /// whose patch lies at `at_G` (on it, in {G}), the closest by angle / max_normal_angle + gap /
  /// max_distance. The gap is plane_gap_at(Pi_G, ., at_G), or |d − d'| without distance_at_patch.
  std::optional<long> associate(const std::map<long, Vec3>& planes_G, const Vec3& Pi_G, const Vec3& at_G) const;

 private:
  struct Observation {
    Timestamp t = 0;  ///< clone key
    Vec3 Pi_C = Vec3::Zero();
    Mat3 L_inv = Mat3::Identity();  ///< inverse Cholesky factor of the measurement covariance
    std::vector<Vec3> hull_C;       ///< the extracted plane's convex hull, {C}
  };
  /// What the updater keeps of a landmark besides the state.
  struct Landmark {
    long last_seen = 0;     ///< frame count of its last update
    /// Frame count of its last absorption of a ghost (merge): from then on it is seen again for
    /// max_unseen_frames, so that the wall of a matched revisit does not start ghosts anew.
    long last_absorbed = -1;
    double max_area = 0.0;  ///< largest observed area, m²
    int observations = 0;   ///< frames whose planes updated or initialized it
    /// Its outline: convex, counter-clockwise in (u, v) of a basis fixed at its first estimate.
    Vec3 origin = Vec3::Zero(), axis_u = Vec3::UnitX(), axis_v = Vec3::UnitY();
    std::vector<Eigen::Vector2d> hull;
    /// Its latest observation and that observation's Π and hull in {G} at the clone's estimate
    /// then (drift detection's local map).
    std::optional<Observation> latest;
    Vec3 latest_Pi_G = Vec3::Zero();
    std::vector<Vec3> latest_hull_G;
    long merge_into = -1;  ///< ≥ 0: a ghost of that landmark, marginalized at the next update
    /// Σ of the observed unit normals in {G} and their count (MapPlane::normal_spread_deg).
    Vec3 sum_n_G = Vec3::Zero();
    int normals = 0;
  };
  /// Records an observation of landmark `id` (at ^G Π = Pi_G): its area, frame and outline.
  void record(const State& state, long id, const Vec3& Pi_G, const Observation& o, double area);
  /// Adds points of {G} (projected on the plane's in-plane basis) to the landmark's outline.
  static void extend_outline(Landmark& l, const std::vector<Vec3>& x_G);
  std::vector<Vec3> outline_points(const Landmark& l, const Vec3& Pi_G) const;
  /// A local-map entry: the latest observation of `l`, its Π and hull moved to {G}.
  MapPlane latest_entry(const State& state, long id, const Landmark& l) const;
  void marginalize_merged(State& state, PlaneUpdateStats& s);
  MapPlane map_entry(const State& state, long id, const PlaneLandmark& p) const;
  struct Candidate {
    Vec3 Pi_G = Vec3::Zero();  ///< latest estimate in {G}
    std::vector<Observation> obs;
    double max_area = 0.0;  ///< m²
  };
  std::optional<Observation> prepare(const PlaneObservation& p, Timestamp t) const;
  /// The whitened rows of one observation at plane value Pi_G (of `plane` when it is a landmark):
  /// H_x over the clone and the estimated extrinsics (`vars`), H_f over ^G Π.
  bool linearize(const State& state, const PlaneLandmark* plane, const Vec3& Pi_G, const Observation& o,
                 std::vector<const Variable*>& vars, MatX& H_x, VecX& r, MatX* H_f) const;
  double gate_multiplier(int dof) const;
  bool update_landmark(State& state, long id, const Observation& o);
  bool add_landmark(State& state, long id, const Candidate& c);
  void promote_candidates(State& state, PlaneUpdateStats& s);
  void marginalize_lost(State& state, PlaneUpdateStats& s);

  PlaneUpdaterOptions options_;
  long frame_ = 0;
  long next_id_ = 0;
  std::map<long, Candidate> candidates_;
  std::map<long, Landmark> landmarks_;  ///< by landmark id, for those in the state
  std::vector<MapPlane> retired_;       ///< marginalized landmarks, their last estimate
  std::vector<long> retired_seen_;      ///< the frame count of each retired landmark's last update
};

}  // namespace pgdvio
