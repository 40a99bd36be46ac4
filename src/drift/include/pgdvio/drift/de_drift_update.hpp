#pragma once
// The de-drift update (Sec. III-F, Eq. 23): once a detection pairs drifting plane landmarks Π_d
// (the local map) with older ones Π_r (the global map, taken as drift-free), each pair is the
// measurement
//   z_r = ^G Π_d − ^G Π_r + n_r,   n_r ~ N(0, σ² I),   z_r = 0,
// with Π_r a constant (not a state variable, even while it is still in the state). The residual
// is linear in the state (H = I on Π_d), so iterating the EKF would not change it; what is far from
// linear is the state's own covariance, which ties the pose to the planes by Jacobians taken
// before the drift was known. A ghost of half a metre and several degrees is moved by a linear
// regression of the pose on the planes' offsets; first the rigid motion the pairs show (a yaw
// about gravity and a translation: the directions the filter cannot observe, in which the whole
// current estimate drifts together) is removed exactly, then the update uses what remains.
// docs/drift-update.md has the math and the measurement.
//
//   DeDriftResult r = de_drift_update(state, pairs, moving_planes, up_G, options);
#include <vector>

#include "pgdvio/core/so3.hpp"
#include "pgdvio/state/state.hpp"

namespace pgdvio {

struct DeDriftOptions {
  /// σ of n_r on each axis of Π, m. The error of the reference plane plus the fit of the drifting
  /// one: the longest-tracked planes of 20 s of the simulated office hold σ(Π) of 0.001-0.022 m
  /// per axis in planes.json.
  double sigma = 0.02;
  /// Remove the rigid yaw + translation the pairs show before the EKF update (off: a plain
  /// single update, for comparison).
  bool prealign = true;
  /// The alignment's closest points and yaw about the IMU position (false: about the origin of
  /// {G}, where a plane's yaw weight is its squared distance from where {G} began; align_planes).
  /// Off by default: not yet measured on the scenes (docs/drift-update.md, "The lever arm").
  bool align_about_pose = false;
  /// The alignment is applied first only when its yaw is at least this, degrees; a smaller
  /// correction is left to the EKF update alone, which weighs the pairs against the filter's
  /// covariance instead of moving the pose by all of it. The alignment exists for the yaw the
  /// EKF's linearization gets wrong: on the 0.5 m / 5° ghost of test_de_drift_update the plain
  /// update leaves 4× the pose error. Every detection measured on the scenes had a yaw of 2.9° or
  /// less (office seed 2 0.12°, figure-eight-handheld seeds 1-3 0.45-2.89°), and there the EKF
  /// alone gave the lower RMSE ATE on every run (docs/drift-update.md). 4 lies between; 0: always.
  double prealign_min_yaw_deg = 4.0;
  int max_align_iterations = 10;  ///< Gauss-Newton steps of the rigid alignment at most, count
  /// The pairs' offsets Π_d − Π_r, before anything moves, against what the filter's covariance
  /// of that difference allows (χ² with 3 per pair; both planes' covariance and, for a reference
  /// still in the state, their cross-covariance): above this quantile the detection is not
  /// applied. Off (1) by default: the filter underestimates its own drift, and the gate refused
  /// every true revisit the detector found. On figure-eight-handheld seed 2 (320×240) it refused
  /// all 45 acceptances at the corridor revisit (χ² 57-80 against 27.9-37.7 at 99.9 %, where the
  /// estimate was 3° off in yaw); with it off, two were applied and the RMSE ATE went from 0.62 to
  /// 0.18 m. On twin-rooms it once refused one of three false detections (before the detector's
  /// constraint check and the drift stage's exclusions, which now leave none); a ghost of
  /// 0.5 m / 5° within a prior that holds it has χ² 4.9-13.5 on 12 dof (test_de_drift_update).
  /// probability; 1 turns the gate off
  double gate_confidence = 1.0;
  /// The correction gate: the pose change that the pairs' rigid alignment implies, c = [ψ, δp]
  /// (the yaw about gravity and the IMU position's shift: the four directions a VIO drifts in),
  /// against the filter's covariance of the pose in those directions scaled by
  /// `correction_covariance_scale`: cᵀ (κ C)⁻¹ c above the χ²(4) quantile → the detection is not
  /// applied. A revisit after drift asks for a correction the filter's uncertainty allows; a
  /// match of planes that only resemble each other asks for one far outside it. probability; 1
  /// turns it off. On twin-rooms at 640×480 (no drift) the five false detections asked for
  /// 228-10 735 × C on (ψ, x, y), the right ones elsewhere (office 34.5 s, figure-eight-handheld
  /// seed 2 at its revisit) 32-114 (docs/drift-update.md, "The correction gate").
  double correction_confidence = 0.999;
  /// κ, how much the pose covariance is widened for the correction gate, unitless. The filter's
  /// covariance is smaller than its error: the pose NEES on rendered images is 61.7 (position)
  /// and 14.7 (orientation) where 3 is consistent (README), 20× and 5×; 10 lies between, and
  /// between the right corrections (≤ 114 × C) and the false ones (≥ 228 × C) measured.
  double correction_covariance_scale = 10.0;

  template <class V>
  void visit(V& v) {
    v("sigma", sigma, "std of the de-drift residual n_r per axis of the plane, m");
    v("prealign", prealign, "remove the pairs' rigid yaw + translation before the EKF update");
    v("align_about_pose", align_about_pose, "rigid alignment about the IMU position (false: about the origin of {G})");
    v("prealign_min_yaw_deg", prealign_min_yaw_deg, "the alignment is applied first only for a yaw at least this large, degrees (0: always)");
    v("max_align_iterations", max_align_iterations, "Gauss-Newton steps of the rigid alignment at most");
    v("gate_confidence", gate_confidence, "chi^2 quantile the pairs' offsets must stay within under the covariance (1: no gate)");
    v("correction_confidence", correction_confidence, "chi^2(4) quantile the implied pose correction (yaw, position) must stay within under the scaled pose covariance (1: no gate)");
    v("correction_covariance_scale", correction_covariance_scale, "factor on the pose covariance for the correction gate (the filter's overconfidence)");
  }
};

/// One accepted pair: the drifting landmark (in the state) and the reference's closest point.
struct DeDriftPair {
  long drifting_id = 0;      ///< plane landmark in the state (Π_d)
  Vec3 Pi_r = Vec3::Zero();  ///< ^G Π_r, held fixed, m
  /// Π_r's landmark id while it is still in the state (-1: marginalized). Only the gate uses it:
  /// the two planes' difference is tested with their cross-covariance, where the uncertainty of
  /// {G} itself (global yaw and position) cancels.
  long reference_id = -1;
  Mat3 cov_r = Mat3::Zero();  ///< a marginalized Π_r's last covariance, m² (the gate)
};

/// A rigid motion of {G}: x ↦ R x + t.
struct RigidMotion {
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();
};

struct DeDriftResult {
  bool applied = false;        ///< false: no usable pair, or the gate refused (nothing changed)
  bool gated = false;          ///< refused by the gate: the offsets are beyond the covariance
  double innovation_chi2 = 0.0;  ///< the pairs' offsets before the update, χ² (gate_confidence)
  double gate = 0.0;           ///< the threshold it was compared against
  bool correction_gated = false;  ///< refused by the correction gate (correction_confidence)
  /// The implied pose correction [ψ, δp] against the scaled pose covariance, cᵀ (κ C)⁻¹ c
  double correction_mahalanobis2 = 0.0;
  double correction_gate = 0.0;  ///< the χ²(4) threshold it was compared against
  int pairs = 0;               ///< pairs used
  RigidMotion alignment;       ///< the rigid motion removed first (identity without prealign)
  double chi2 = 0.0;           ///< rᵀ S⁻¹ r of the EKF update's residual (after the alignment)
  double translation_m = 0.0;  ///< how far the current IMU position moved, m
  double rotation_deg = 0.0;   ///< how far the current IMU orientation turned, degrees
};

/// The rms lever arm |a × Π| of the planes `Pi` about the unit axis `a`, m (at least 1 mm): the
/// scale of the yaw column of yaw_translation_jacobian, so ψ·lever is in metres like t.
double yaw_lever_arm(const std::vector<Vec3>& Pi, const Vec3& a);

/// dΠ/d[ψ·lever, t] of the plane Π (unit normal `n`) under a left step (Exp(ψ a), t): Π turns
/// about a, a × Π, and d moves by nᵀt, n nᵀ. The rows of the normal matrix that align_planes
/// solves and that the constraint check (constraint_check.hpp) bounds from below.
Eigen::Matrix<double, 3, 4> yaw_translation_jacobian(const Vec3& Pi, const Vec3& n, const Vec3& a, double lever);

/// The yaw about `up_G` and the translation that best move the planes `from` onto `to`
/// (Σ |T(Π_from) − Π_to|², Gauss-Newton); directions the planes do not constrain (e.g. a
/// translation along every wall of a corridor) are left at zero. The closest points are taken
/// about `pivot` (the planes' n·(x − pivot) = d − n·pivot), and the yaw turns about it: a yaw moves
/// Π by a × Π, so the yaw information of a plane is its squared lever arm |a × Π|², and with
/// closest points about the origin of {G} that lever is the plane's distance from wherever {G}
/// began. About the camera it is the plane's distance from the camera, whose view the drift
/// turns, and the directions left alone are left alone at the camera (the pose does not move
/// along them). The result is the same motion of {G} whatever the pivot when the planes fit
/// exactly; with noise it weights the planes by where they are from the pivot.
RigidMotion align_planes(const std::vector<Vec3>& from, const std::vector<Vec3>& to, const Vec3& up_G,
                         int max_iterations, const Vec3& pivot = Vec3::Zero());

/// The change of the IMU pose that the rigid motion T of {G} implies, [ψ, δp] (ψ about `a`, up,
/// δp = R p + t − p), and the filter's covariance of the pose in those directions from `P_pose`,
/// the covariance of [δθ, δp] (the yaw of the body-frame orientation error δθ is aᵀ R_ItoG δθ,
/// docs/conventions.md).
struct PoseCorrection {
  Eigen::Vector4d c = Eigen::Vector4d::Zero();
  Eigen::Matrix4d C = Eigen::Matrix4d::Zero();
  double mahalanobis2(double scale) const { return c.dot((scale * C).ldlt().solve(c)); }
};
PoseCorrection pose_correction(const Vec3& p_IinG, const Mat3& R_GtoI, const Eigen::Matrix<double, 6, 6>& P_pose,
                               const RigidMotion& T, const Vec3& a);
/// The same for the state's current IMU pose and its covariance.
PoseCorrection pose_correction(const State& state, const RigidMotion& T, const Vec3& a);

/// Applies the pairs to `state`: with `prealign`, first the rigid alignment of the drifting planes
/// onto the references, applied to the IMU, the clones, the SLAM points and the planes in
/// `moving_planes` (the local map; the drifting ones are added), then one EKF update with all
/// pairs' residuals stacked.
DeDriftResult de_drift_update(State& state, const std::vector<DeDriftPair>& pairs,
                              const std::vector<long>& moving_planes, const Vec3& up_G,
                              const DeDriftOptions& options);

}  // namespace pgdvio
