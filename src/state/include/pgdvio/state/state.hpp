#pragma once
// The filter state of Eq. (1)-(5) and its error-state covariance.
//
//   x = [ x_I (Eq. 2) | x_calib (Eq. 3) | x_C clones (Eq. 4) | x_P points, x_Π planes (Eq. 5) ]
//
// Every estimated quantity is a Variable: a block of the error state with an offset into the
// covariance and a size. The IMU block always comes first (offsets 0..14), then the calibration
// blocks that are estimated online, then clones, points and planes in the order they were added.
// Marginalizing a variable removes its rows/columns and shifts the offsets of the later ones, so
// hold on to `const Variable*` (stable for the life of the variable) and never to raw offsets.
//
// Error convention (docs/conventions.md): rotations stored as R_AtoB take the perturbation
//   R_AtoB = Exp(−δθ) · R̂_AtoB   (i.e. R_BtoA = R̂_BtoA · Exp(δθ)),
// which for the IMU is R_ItoG = R̂_ItoG Exp(δθ) and for the extrinsic R_CtoI = R̂_CtoI Exp(δθ).
// Everything else is additive. Pose blocks (IMU pose, clones) are ordered [δθ, δp].
#include <Eigen/Core>
#include <map>
#include <optional>
#include <vector>

#include "pgdvio/core/camera.hpp"
#include "pgdvio/core/sensor_data.hpp"
#include "pgdvio/core/so3.hpp"
#include "pgdvio/core/time.hpp"
#include "pgdvio/imu/imu_state.hpp"

namespace pgdvio {

using MatX = Eigen::MatrixXd;
using VecX = Eigen::VectorXd;
using Vec6 = Eigen::Matrix<double, 6, 1>;

/// Which calibration parameters are estimated online and their prior uncertainty.
struct StateOptions {
  bool estimate_extrinsics = true;    ///< estimate R_ItoC, p_IinC online (else held fixed)
  bool estimate_time_offset = true;   ///< estimate the camera-IMU time offset online
  bool estimate_intrinsics = false;   ///< estimate λ (9 entries, pgdvio/core/camera.hpp) online
  /// Estimate the depth camera's scale s online: a depth image reads s times the true depth
  /// (structured-light and stereo sensors are off by 1-3 % when their calibration drifts). Depth
  /// rows and plane measurements are predicted as s times the geometry; the IMU and the tracks'
  /// parallax make s observable as soon as the camera translates.
  bool estimate_depth_scale = false;
  double sigma_extrinsic_rot = 0.01;  ///< prior std of the extrinsic rotation, rad
  double sigma_extrinsic_pos = 0.01;  ///< prior std of the extrinsic translation, m
  double sigma_time_offset = 0.005;   ///< prior std of the time offset, s
  double sigma_focal = 1.0;           ///< prior std of fx, fy, px
  double sigma_center = 1.0;          ///< prior std of cx, cy, px
  double sigma_distortion = 0.005;    ///< prior std of each distortion coefficient, unitless
  double sigma_depth_scale = 0.02;    ///< prior std of the depth scale s (estimate_depth_scale), unitless
  /// First-estimate Jacobians (FEJ): every Jacobian of the propagation and of the measurements
  /// is evaluated at the variable's first estimate (the propagated value for the IMU and clones,
  /// the initial value for landmarks) instead of the latest one. Evaluated at the latest values,
  /// the linearized system gains information about the global yaw and position, which no
  /// measurement holds: the filter becomes overconfident in yaw and the gyroscope bias.
  bool first_estimate_jacobians = true;

  template <class V>
  void visit(V& v) {
    v("estimate_extrinsics", estimate_extrinsics, "estimate R_ItoC, p_IinC online");
    v("estimate_time_offset", estimate_time_offset, "estimate the camera-IMU time offset online");
    v("estimate_intrinsics", estimate_intrinsics, "estimate camera intrinsics online");
    v("estimate_depth_scale", estimate_depth_scale, "estimate the depth image's scale error online");
    v("sigma_extrinsic_rot", sigma_extrinsic_rot, "prior std of extrinsic rotation, rad");
    v("sigma_extrinsic_pos", sigma_extrinsic_pos, "prior std of extrinsic translation, m");
    v("sigma_time_offset", sigma_time_offset, "prior std of the time offset, s");
    v("sigma_focal", sigma_focal, "prior std of fx, fy, px");
    v("sigma_center", sigma_center, "prior std of cx, cy, px");
    v("sigma_distortion", sigma_distortion, "prior std of distortion coefficients");
    v("sigma_depth_scale", sigma_depth_scale, "prior std of the depth scale (estimate_depth_scale), unitless");
    v("first_estimate_jacobians", first_estimate_jacobians,
      "evaluate Jacobians at first estimates (FEJ), so global yaw and position stay unobservable");
  }
};

/// One block of the error state. `offset < 0` means the quantity is held fixed (not estimated):
/// Jacobian columns given for it are ignored by the EKF operations.
struct Variable {
  enum class Kind {
    kImuPose,       ///< [δθ, δp] of the current IMU pose, 6
    kImuVel,        ///< δv, 3
    kImuBg,         ///< δbg, 3
    kImuBa,         ///< δba, 3
    kExtrinsicRot,  ///< δθ of R_ItoC, 3
    kExtrinsicPos,  ///< δp_IinC, 3
    kTimeOffset,    ///< δt_d, seconds, 1
    kIntrinsics,    ///< δλ, 9 (CameraModel::kNumIntrinsics)
    kDepthScale,    ///< δs of the depth scale, 1
    kClone,         ///< [δθ, δp] of a cloned IMU pose, 6
    kPoint,         ///< δ ^G f, 3
    kPlane,         ///< δ ^G Π, 3
  };
  Kind kind;
  int size = 0;
  int offset = -1;  ///< first row/column in the covariance; -1 if held fixed
  bool active() const { return offset >= 0; }
};

/// A cloned IMU pose of the sliding window, Eq. (4), keyed by its camera timestamp.
struct Clone {
  Timestamp t = 0;  ///< the camera frame's stamp on the camera clock, ns (the key)
  Mat3 R_GtoI = Mat3::Identity();
  Vec3 p_IinG = Vec3::Zero();
  /// Where measurement Jacobians are evaluated: the propagated pose the clone was taken at with
  /// first-estimate Jacobians, else the current pose (StateOptions::first_estimate_jacobians).
  Mat3 R_GtoI_lin = Mat3::Identity();
  Vec3 p_IinG_lin = Vec3::Zero();
  Variable var{Variable::Kind::kClone, 6};
};

/// A SLAM point in the state, Eq. (5), keyed by its track id.
struct SlamPoint {
  long id = 0;
  Vec3 p_FinG = Vec3::Zero();  ///< ^G f, m
  Variable var{Variable::Kind::kPoint, 3};
  Vec3 p_FinG_lin = Vec3::Zero();  ///< Jacobians' linearization point (see Clone::R_GtoI_lin)
};

/// A plane in the state, closest-point form ^G Π = n d (d >= 0), keyed by its id.
struct PlaneLandmark {
  long id = 0;
  Vec3 Pi_G = Vec3::Zero();  ///< ^G Π, m
  Variable var{Variable::Kind::kPlane, 3};
  Vec3 Pi_G_lin = Vec3::Zero();  ///< Jacobians' linearization point (see Clone::R_GtoI_lin)
};

/// Outcome of an EKF update or landmark initialization.
struct UpdateResult {
  bool accepted = false;  ///< false: rejected by the chi² gate (state untouched)
  double chi2 = 0.0;      ///< rᵀ S⁻¹ r of the gated residual
  double threshold = 0.0; ///< the gate it was compared against
  int dof = 0;            ///< residual dimension that was gated
};

/// The right factor M of the first-estimate transition Φ_FEJ = Φ M, where Φ is the IMU error
/// transition linearized at the current state `cur` and `lin` the first estimate. Only the
/// orientation column of M differs from I:
///   M_θθ = R̂_GtoI R_GtoI,linᵀ,  M_pθ = −⌊p̂ − p_lin⌋ R_ItoG,lin,  M_vθ = −⌊v̂ − v_lin⌋ R_ItoG,lin,
/// so that M maps the unobservable yaw direction at `lin` onto the one at `cur` (the translation
/// directions are the same at both), and Φ M maps it onto the one at the propagated state.
/// Φ M equals Φ evaluated with the first estimates in place of the current ones.
Mat15 fej_transition(const ImuState& lin, const ImuState& cur);

/// A plane's closest point moved by the rigid transform x ↦ R x + t of {G}: n' = R n,
/// d' = d + n'ᵀ t. `J` (optional) = dΠ'/dΠ.
Vec3 transform_plane(const Mat3& R, const Vec3& t, const Vec3& Pi, Mat3* J = nullptr);

class State {
 public:
  /// A state at the calibration's values with an empty window. The IMU covariance starts at zero;
  /// the initializer sets it with set_imu_covariance().
  State(const StateOptions& options, const SensorCalibration& calib);

  // Copyable (tests snapshot states): variables are held by value, so a `const Variable*`
  // obtained from one State refers to that State only.

  // ---- Means -----------------------------------------------------------------------------------
  const ImuState& imu() const { return imu_; }
  /// Replaces the IMU mean (the initializer; propagate() does it during normal operation).
  void set_imu(const ImuState& imu) { imu_ = imu_lin_ = imu; }
  /// The IMU state the next propagation's Φ is linearized at: with first-estimate Jacobians the
  /// last propagated value (before the updates since), else the current one.
  const ImuState& imu_linearization() const { return imu_lin_; }
  const Mat3& R_ItoC() const { return R_ItoC_; }
  const Vec3& p_IinC() const { return p_IinC_; }
  /// t_imu = t_cam + time_offset, seconds (docs/conventions.md).
  double time_offset() const { return time_offset_; }
  const CameraModel& camera() const { return camera_; }
  /// The depth images' scale: a depth image reads depth_scale() times the true depth (1 unless
  /// StateOptions::estimate_depth_scale).
  double depth_scale() const { return depth_scale_; }
  const StateOptions& options() const { return options_; }

  const std::map<Timestamp, Clone>& clones() const { return clones_; }
  const std::map<long, SlamPoint>& points() const { return points_; }
  const std::map<long, PlaneLandmark>& planes() const { return planes_; }
  const Clone* clone_at(Timestamp t) const;
  const SlamPoint* point(long id) const;
  const PlaneLandmark* plane(long id) const;

  // ---- Variables (for the compact Jacobians) ---------------------------------------------------
  const Variable& imu_pose_var() const { return imu_vars_[0]; }
  const Variable& imu_vel_var() const { return imu_vars_[1]; }
  const Variable& imu_bg_var() const { return imu_vars_[2]; }
  const Variable& imu_ba_var() const { return imu_vars_[3]; }
  const Variable& extrinsic_rot_var() const { return calib_vars_[0]; }
  const Variable& extrinsic_pos_var() const { return calib_vars_[1]; }
  const Variable& time_offset_var() const { return calib_vars_[2]; }
  const Variable& intrinsics_var() const { return calib_vars_[3]; }
  const Variable& depth_scale_var() const { return calib_vars_[4]; }

  // ---- Covariance ------------------------------------------------------------------------------
  int dim() const { return static_cast<int>(P_.rows()); }
  const MatX& covariance() const { return P_; }
  /// Joint covariance of the listed variables (fixed ones contribute nothing), in list order.
  MatX covariance_of(const std::vector<const Variable*>& vars) const;
  /// Sets the 15x15 IMU block (and zeroes its cross terms): the initializer's prior.
  void set_imu_covariance(const Mat15& P_imu);

  // ---- EKF operations --------------------------------------------------------------------------
  /// Covariance propagation on the IMU block: P_II ← Φ P_II Φᵀ + Q, P_Ix ← Φ P_Ix;
  /// the IMU mean becomes `imu_new` (computed by the propagator with the same linearization from
  /// the current IMU state). With first-estimate Jacobians Φ is re-linearized at
  /// imu_linearization() first (fej_transition), and imu_new becomes the next linearization point.
  void propagate(const ImuState& imu_new, const Mat15& Phi, const Mat15& Q);

  /// Stochastic cloning of the current IMU pose under key `t_cam`. If the time offset is
  /// estimated, `d_pose_d_td` = d[δθ, δp]/dt_d of the clone (the body angular rate ω in {I} and
  /// the velocity ^G v at the clone time, as the clone's time on the IMU clock is t_cam + t_d) adds
  /// the cross-correlation with the time offset. Returns the new clone.
  const Clone& clone(Timestamp t_cam, const std::optional<Vec6>& d_pose_d_td = std::nullopt);

  /// EKF update with r = z − h(x̂) ≈ H δx + n, n ~ N(0, R). H is compact: its columns are the
  /// listed variables' blocks, concatenated in list order (sum of sizes == H.cols()); columns of
  /// fixed variables are dropped. Applies the correction with the retractions above and keeps P
  /// symmetric. No gating here: call chi2_test() first if wanted.
  void update(const std::vector<const Variable*>& vars, const MatX& H, const VecX& r, const MatX& R);
  /// As above with R = σ² I.
  void update(const std::vector<const Variable*>& vars, const MatX& H, const VecX& r, double sigma2);

  /// Chi² gate: rᵀ (H P Hᵀ + R)⁻¹ r against `multiplier` × the 95% quantile of χ²(dim r).
  UpdateResult chi2_test(const std::vector<const Variable*>& vars, const MatX& H, const VecX& r,
                         const MatX& R, double multiplier = 1.0) const;

  /// Adds a SLAM point from its linearized measurements r ≈ H_x δx + H_f δf + n, n ~ N(0, σ² I),
  /// with the prior mean `p_FinG` (the triangulated point): the new block and its cross-covariance
  /// follow from inverting H_f. With more rows than 3, H_f is QR-split: 3 rows initialize the point,
  /// the rest (independent of the point) are chi²-gated (`multiplier`) and used as an update. If
  /// H_f is square and invertible the point is initialized without gating. Returns
  /// `accepted == false` (state untouched) if the gate rejects or H_f is rank-deficient.
  /// `p_FinG_lin` is the point the Jacobians were evaluated at, the point's linearization point
  /// from then on with first-estimate Jacobians (default: `p_FinG`).
  UpdateResult add_point(long id, const Vec3& p_FinG, const std::vector<const Variable*>& vars,
                         const MatX& H_x, const MatX& H_f, const VecX& r, double sigma2,
                         double multiplier = 1.0, const std::optional<Vec3>& p_FinG_lin = std::nullopt);
  /// Same for a plane in closest-point form ^G Π.
  UpdateResult add_plane(long id, const Vec3& Pi_G, const std::vector<const Variable*>& vars,
                         const MatX& H_x, const MatX& H_f, const VecX& r, double sigma2,
                         double multiplier = 1.0, const std::optional<Vec3>& Pi_G_lin = std::nullopt);

  /// Adds `variance` (≥ 0) to each diagonal entry of one variable's covariance: isotropic process
  /// noise on a landmark that is not fixed (a SLAM point whose track drifts).
  void add_noise(const Variable& var, double variance);

  /// Removes a clone / point / plane with its covariance rows and columns.
  void marginalize_clone(Timestamp t_cam);
  void marginalize_point(long id);
  void marginalize_plane(long id);
  /// The oldest clone's key (nullopt if the window is empty).
  std::optional<Timestamp> oldest_clone() const;

  /// x ← x ⊞ δx over the whole state (dim() entries), with the retractions above. Public so tests
  /// can perturb with exactly the estimator's retraction.
  void apply_correction(const VecX& dx);

  /// Moves the estimate rigidly in {G} by T = (R_T, t_T), x ← T ∘ x: R_ItoG ← R_T R_ItoG,
  /// p ← R_T p + t_T, v ← R_T v for the IMU and every clone, f ← R_T f + t_T for every SLAM point,
  /// and ^G Π ← T(Π) for the planes listed in `planes` (the others stay where they are). The
  /// linearization points move alike, so the first estimates stay one mutually consistent set. The
  /// covariance follows the error state: P ← J P Jᵀ, where the body-frame rotation errors are
  /// unchanged, position, velocity and point errors rotate by R_T, and plane errors by dT(Π)/dΠ.
  /// Used by the de-drift update (pgdvio/drift/de_drift_update.hpp).
  void transform_rigid(const Mat3& R_T, const Vec3& t_T, const std::vector<long>& planes);

  /// The 95% quantile of χ²(dof), cached.
  static double chi2_quantile95(int dof);

 private:
  void init_calibration_covariance();
  int append_block(int size);  // grows P with a zero block, returns its offset
  void remove_block(int offset, int size);
  /// P H_xᵀ for compact H (dim × rows).
  MatX PHt(const std::vector<const Variable*>& vars, const MatX& H) const;
  /// H P Hᵀ for compact H (rows × rows).
  MatX HPHt(const std::vector<const Variable*>& vars, const MatX& H, const MatX& PHt_full) const;
  UpdateResult add_landmark(Variable& var, Vec3& mean, const std::vector<const Variable*>& vars,
                            const MatX& H_x, const MatX& H_f, const VecX& r, double sigma2,
                            double multiplier);
  std::vector<Variable*> all_vars();

  StateOptions options_;
  ImuState imu_;
  ImuState imu_lin_;  // see imu_linearization()
  Mat3 R_ItoC_ = Mat3::Identity();
  Vec3 p_IinC_ = Vec3::Zero();
  double time_offset_ = 0.0;
  double depth_scale_ = 1.0;
  CameraModel camera_;
  Variable imu_vars_[4] = {{Variable::Kind::kImuPose, 6, 0},
                           {Variable::Kind::kImuVel, 3, 6},
                           {Variable::Kind::kImuBg, 3, 9},
                           {Variable::Kind::kImuBa, 3, 12}};
  Variable calib_vars_[5] = {{Variable::Kind::kExtrinsicRot, 3},
                             {Variable::Kind::kExtrinsicPos, 3},
                             {Variable::Kind::kTimeOffset, 1},
                             {Variable::Kind::kIntrinsics, CameraModel::kNumIntrinsics},
                             {Variable::Kind::kDepthScale, 1}};
  std::map<Timestamp, Clone> clones_;
  std::map<long, SlamPoint> points_;
  std::map<long, PlaneLandmark> planes_;
  MatX P_;
};

}  // namespace pgdvio
