#pragma once
// The point feature update of Sec. III-C (Eq. 12-13), after OpenVINS' MSCKF + SLAM scheme
// (plus, by default, the measured depth as an extra measurement row; see depth_measurements):
//  - MSCKF features (lost tracks, or tracks reaching the clone about to be marginalized) are
//    triangulated with depth fusion, their Jacobian H_f is removed by left-nullspace projection,
//    each is chi²-gated, and the stack is compressed by QR before one EKF update;
//  - long tracks are promoted into the state as SLAM points (with cross-covariance), updated with
//    every new observation and marginalized when lost.
//
//   PointUpdater updater(options);
//   // per frame, after the clone for frame.t exists in the state:
//   PointUpdateStats s = updater.update(state, tracker.track(rgbd), clone_to_marginalize);
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "pgdvio/points/feature_database.hpp"
#include "pgdvio/points/noise_estimator.hpp"
#include "pgdvio/points/point_tracker.hpp"
#include "pgdvio/points/triangulation.hpp"
#include "pgdvio/state/state.hpp"

namespace pgdvio {

struct PointUpdaterOptions {
  TriangulationOptions triangulation;  ///< depth-fused (or bearing-only) triangulation
  double pixel_sigma = 1.0;            ///< reprojection noise of a measurement (nominal), pixels
  /// Scales pixel_sigma and the triangulation's depth σ by the noise measured online (a floor of
  /// 1: never below the nominal values). On TUM fr1/rpy the nominal 1 px left 123 of 142 frames
  /// without a visual update; see noise_estimator.hpp.
  NoiseEstimatorOptions noise;
  double chi2_confidence = 0.95;       ///< chi² gate quantile (0.95 or 0.99), probability
  double chi2_multiplier = 1.0;        ///< scales the gate threshold, unitless
  int min_track_length = 3;            ///< clones an MSCKF feature must be seen in, count
  int max_msckf_features = 60;         ///< MSCKF features used per update (longest first), count
  bool use_slam = true;                ///< keep long tracks in the state as SLAM points
  int max_slam_points = 25;            ///< SLAM points in the state at most, count
  int slam_track_length = 8;           ///< clones a track must span to be promoted, count
  /// Also use each valid depth as a measurement row (z − ẑ, noise from the triangulation's depth
  /// model) in the MSCKF, SLAM initialization and SLAM updates; ignored when the triangulation
  /// does not use depth (mono). Off = the paper's 2D-only model h(x) of Eq. (12), where depth
  /// only sets the linearization point: on the simulator that is hardly better than mono, while
  /// the depth rows cut the position error 3-8x (tests/points/test_point_updater_sim.cpp).
  bool depth_measurements = true;
  /// A track without a valid depth (with depth rows on, a depth makes a track well constrained:
  /// every update measures it again) is promoted only if the parallax of its own views places
  /// the point to within this fraction of its range (largest std of the triangulation,
  /// point_sigma, over the distance to the newest view); the others stay MSCKF tracks. A point
  /// seen with little parallax (standing still) is nearly unconstrained along its ray, and SLAM
  /// updates linearized there made the filter overconfident: 20-seed office NEES at the
  /// simulator's noise, position / orientation 4.6 / 57 without the check, 3.8 / 2.3 with it
  /// (tests/estimator/test_nees_pipeline.cpp). 0.05 is a range of about 50 baselines at 1 px
  /// over a 500 px focal length. Unitless; 0 = off.
  double slam_max_relative_sigma = 0.05;
  /// The same bound when the triangulation uses no depth at all (mono). There the scale rests on
  /// the points' parallax alone, and while driving at constant velocity their depth errors fed
  /// spurious scale information at 0.05: the corridor-loop speed decayed to a third with a
  /// covariance of a few mm/s and the filter diverged at the first turn (ATE 9.2 m; 0.53 m at
  /// 0.01). With depth the scale is measured, and 0.01 would drop the far points of a long
  /// corridor that help (points-mode corridor-loop ATE 0.29 m at 0.05, 0.51 m at 0.01).
  /// Unitless; 0 = off.
  double mono_slam_max_relative_sigma = 0.01;
  /// A SLAM point is where its track's pixel is, and a frame-to-frame KLT track drifts from the
  /// surface point it started on like a random walk (bench_nees_rendered --depth-check: 1.49 px
  /// RMS at 10-14 frames, 2.58 px at 25-29). Each frame a SLAM point is observed, its covariance
  /// grows by (this · depth / fx)² per axis: the point moves by this many pixels per frame, 1σ.
  /// 0 = a fixed point (default: 0.5 brings the rendered-image NEES from 61.7 / 14.7 to 22.3 /
  /// 8.1 but costs TUM fr1/rpy 0.0159 -> 0.0188 m; README, NEES).
  double slam_drift_px = 0.0;
  /// A SLAM point whose track slides (KLT following a crease, a depth error that holds from
  /// frame to frame) is seen with a bias: its innovations, whitened by their covariance
  /// S = H P Hᵀ + σ²I, have a mean, where a consistent point's are white. Over its last this many
  /// updates, a SLAM point whose sum of whitened pixel innovations w has |Σw|²/n above the χ²₂
  /// quantile slam_bias_confidence is marginalized and its track starts over. S is the prior
  /// innovation covariance (before this frame's update, the point's own state included): the one
  /// for which a consistent filter's innovations are white and independent over time; the
  /// posterior residual would be shrunk by the update and correlated with it. Updates, 0 = off
  /// (docs/config.md for the measured figures).
  int slam_bias_window = 0;
  double slam_bias_confidence = 0.99;  ///< χ²₂ quantile of the bias test above

  template <class V>
  void visit(V& v) {
    v.section("triangulation", triangulation);
    v("pixel_sigma", pixel_sigma, "reprojection noise of a measurement (nominal), pixels");
    v.section("noise", noise);
    v("chi2_confidence", chi2_confidence, "chi2 gate quantile (0.95 or 0.99)");
    v("chi2_multiplier", chi2_multiplier, "scales the chi2 gate threshold");
    v("min_track_length", min_track_length, "clones an MSCKF feature must be seen in, count");
    v("max_msckf_features", max_msckf_features, "MSCKF features used per update, count");
    v("use_slam", use_slam, "keep long tracks in the state as SLAM points");
    v("max_slam_points", max_slam_points, "SLAM points in the state at most, count");
    v("slam_track_length", slam_track_length, "clones a track must span to be promoted, count");
    v("depth_measurements", depth_measurements, "use valid depth as a measurement row too");
    v("slam_max_relative_sigma", slam_max_relative_sigma,
      "largest std over range of a track without depth to be promoted (0 = off), unitless");
    v("mono_slam_max_relative_sigma", mono_slam_max_relative_sigma,
      "the same without depth in triangulation (mono) (0 = off), unitless");
    v("slam_drift_px", slam_drift_px, "random-walk drift of a SLAM point's track per frame, pixels (0 = fixed)");
    v("slam_bias_window", slam_bias_window,
      "SLAM updates over which a point's whitened innovations are tested for a mean (0 = off), count");
    v("slam_bias_confidence", slam_bias_confidence, "chi2_2 quantile of that test");
  }
};

/// The bias test of PointUpdaterOptions::slam_bias_window for one SLAM point: the last `window`
/// whitened innovations (each N(0, I₂) for a consistent point); biased() when their sum's
/// |Σw|²/window exceeds the χ²₂ quantile `confidence`. A sliding window: once full, each new
/// innovation is a test, so over m updates a white point fails about m·(1 - confidence) of them.
class InnovationBiasTest {
 public:
  InnovationBiasTest(int window, double confidence);
  /// Adds w and says whether the window is full and its mean is biased.
  bool add(const Vec2& w);
  double statistic() const;  ///< |Σw|²/n over the window (0 while empty)

 private:
  int window_;
  double threshold_;
  std::deque<Vec2> w_;
};

/// What one update did (counters for the run summary).
struct PointUpdateStats {
  int msckf_candidates = 0;       ///< tracks considered for the MSCKF update
  int msckf_used = 0;             ///< tracks that passed triangulation and the gate
  int msckf_too_short = 0;        ///< seen in fewer than min_track_length clones
  int msckf_no_triangulation = 0; ///< triangulation failed (degenerate / out of range)
  int msckf_rejected = 0;         ///< failed the chi² gate
  int slam_updated = 0;           ///< SLAM points updated with this frame
  int slam_rejected = 0;          ///< SLAM observations that failed the gate
  int slam_added = 0;             ///< tracks promoted to SLAM points
  int slam_add_failed = 0;        ///< promotions refused (triangulation or gate)
  int slam_not_constrained = 0;   ///< candidates left to the MSCKF: too little parallax, no depth
  int slam_lost = 0;              ///< SLAM points marginalized because their track ended
  int slam_biased = 0;            ///< SLAM points marginalized by the bias test (slam_bias_window)
  int slam_out_of_view = 0;       ///< SLAM points marginalized because the estimate puts them out of the image
  int depth_outliers = 0;         ///< depths dropped as inconsistent with their track
  int rows = 0;                   ///< measurement rows in the EKF updates after compression
  /// χ² / dof of every gated MSCKF feature and SLAM observation, accepted and rejected.
  std::vector<double> chi2_accepted, chi2_rejected;
  // Thread CPU time of each step, ms (stage_clock.hpp).
  double msckf_ms = 0.0;          ///< MSCKF: linearize, project, gate, update
  double slam_ms = 0.0;           ///< SLAM point updates, and marginalizing lost SLAM points
  double promotion_ms = 0.0;      ///< choosing and adding SLAM points to the state
};

class PointUpdater {
 public:
  explicit PointUpdater(const PointUpdaterOptions& options = {});

  /// Adds `frame` to the track history and runs the MSCKF and SLAM updates on `state`.
  /// Observations are used only at times that have a clone in `state`. `marginalizing` names the
  /// clone the caller will marginalize right after this call: the tracks seen in it are used now.
  PointUpdateStats update(State& state, const FrameObservations& frame,
                          std::optional<Timestamp> marginalizing = std::nullopt);

  const FeatureDatabase& database() const { return db_; }
  /// Ids of the tracks currently held as SLAM points.
  const std::set<FeatureId>& slam_ids() const { return slam_; }
  /// The gate threshold for `dof` residual entries (quantile × multiplier), cached.
  double chi2_threshold(int dof);
  /// The pixel σ in use (nominal × measured scale), pixels, and the depth σ's factor.
  double pixel_sigma() const { return options_.pixel_sigma * noise_.pixel_scale(); }
  double depth_scale() const { return noise_.depth_scale(); }

 private:
  struct System;
  void marginalize_lost_slam(State& state, const FrameObservations& frame, PointUpdateStats& s);
  /// Splits the non-SLAM tracks into this frame's MSCKF features and SLAM promotions.
  void choose_tracks(const State& state, const FrameObservations& frame,
                     std::optional<Timestamp> marginalizing, std::vector<FeatureId>& msckf,
                     std::vector<FeatureId>& promote_ids, PointUpdateStats& s) const;
  /// Returns the ids it linearized (used or rejected); the others were left for later.
  std::vector<FeatureId> msckf_update(State& state, const std::vector<FeatureId>& ids,
                                      PointUpdateStats& s);
  void slam_update(State& state, const FrameObservations& frame, PointUpdateStats& s);
  void promote(State& state, const std::vector<FeatureId>& ids, PointUpdateStats& s);
  bool linearize_track(const State& state, const FeatureTrack& track, System& out,
                       PointUpdateStats& s, bool sample = false);
  /// S = H P Hᵀ + σ²I of sys's rows, over its own variables (prior: before this frame's update).
  MatX innovation_covariance(const State& state, const System& sys) const;
  bool gate(const State& state, const System& sys, PointUpdateStats& s);
  /// The χ² gate of residual r with its innovation covariance S.
  bool gate(const MatX& S, const VecX& r, PointUpdateStats& s);
  /// The bias test (options_.slam_bias_window) of SLAM point id with this frame's residual r and
  /// its innovation covariance S (pixel rows first).
  bool bias_test(FeatureId id, const MatX& S, const VecX& r);
  /// Whether the track's own views pin the point down (slam_max_relative_sigma, or
  /// mono_slam_max_relative_sigma without depth in triangulation).
  bool well_constrained(const State& state, const FeatureTrack& track) const;
  /// The track's views at clones of the window (with those clones and pixels when asked), at
  /// the clones' current poses or, with `at_linearization`, at their linearization poses.
  std::vector<TriangulationView> track_views(const State& state, const FeatureTrack& track,
                                             std::vector<const Clone*>* clones,
                                             std::vector<Vec2>* pixels,
                                             bool at_linearization = false) const;
  bool use_depth_rows() const { return options_.depth_measurements && options_.triangulation.use_depth; }
  /// Feeds the noise estimator with a solved track's residuals at `f` (original depths `depths`).
  void sample_noise(const std::vector<TriangulationView>& views, const std::vector<double>& depths,
                    const Vec3& f, double focal_px);
  /// The σ in use this frame, from the nominal options and the measured scales.
  void refresh_noise();
  /// The depth row of one view: residual at the current clone pose and point `p_FinG`,
  /// Jacobians at the clone's linearization point and `p_FinG_lin`.
  void add_depth_row(const State& state, const Clone& clone, const Vec3& p_FinG,
                     const Vec3& p_FinG_lin, double depth, int row, int clone_col, int calib_col,
                     System& sys) const;

  /// The observations a SLAM point of `track` is made of: all of them, or, with anchors
  /// (PointObservation::anchor), those aligned to the track's current anchor, at the anchor's
  /// pixel and depth (none while it has no anchor). Without anchors that is `track` itself, not a
  /// copy; otherwise the view is built in `scratch` and returned from there.
  static const FeatureTrack& slam_view(const FeatureTrack& track, FeatureTrack& scratch);

  PointUpdaterOptions options_;
  NoiseEstimator noise_;
  TriangulationOptions tri_;       ///< options_.triangulation with the σ in use this frame
  FeatureDatabase db_;
  std::set<FeatureId> slam_;
  std::map<FeatureId, std::uint32_t> slam_epoch_;  ///< the anchor each SLAM point was promoted from (PointObservation::anchor)
  std::map<int, double> chi2_table_;
  std::map<FeatureId, InnovationBiasTest> slam_bias_;  ///< per SLAM point, with slam_bias_window
};

}  // namespace pgdvio
