#pragma once
// The plane measurement of Sec. III-E: a plane landmark in closest-point form ^G Π = ^G n ^G d
// (n·x = d on the plane, d ≥ 0) seen from the camera of a cloned IMU pose,
//   ^C Π = (R_GtoC ^G n)(^G d − p_CinGᵀ ^G n)                                            (Eq. 15)
// i.e. the plane's point closest to the camera centre, in {C}. Unlike n and d alone it has no
// sign ambiguity and no constraint, so an extracted plane is compared with it directly.
// Jacobians follow the state's error convention (docs/conventions.md, pgdvio/state/state.hpp):
//   clone   R_GtoI = Exp(−δθ) R̂_GtoI, p_IinG additive, ordered [δθ, δp];
//   extrinsics R_ItoC = Exp(−δφ) R̂_ItoC, p_IinC additive; ^G Π additive.
#include <Eigen/Core>
#include <optional>

namespace pgdvio {

struct PlaneMeasurementJacobians {
  Eigen::Matrix<double, 3, 6> d_pose;  ///< w.r.t. the clone [δθ, δp]
  Eigen::Matrix3d d_ext_rot;           ///< w.r.t. δφ of R_ItoC
  Eigen::Matrix3d d_ext_pos;           ///< w.r.t. δp_IinC
  Eigen::Matrix3d d_plane;             ///< w.r.t. δ ^G Π
};

/// ^C Π predicted from the clone pose, the extrinsics and ^G Π (Eq. 15); fills `J` when given.
/// ^G Π must not be zero (a plane through the origin of {G} has no closest-point form).
Eigen::Vector3d predict_plane(const Eigen::Matrix3d& R_GtoI, const Eigen::Vector3d& p_IinG,
                              const Eigen::Matrix3d& R_ItoC, const Eigen::Vector3d& p_IinC,
                              const Eigen::Vector3d& Pi_G, PlaneMeasurementJacobians* J = nullptr);

/// The inverse: ^G Π of a plane observed as ^C Π (the initial guess of a new plane landmark).
/// nullopt when ^C Π is zero (the camera centre on the plane) or the plane passes within
/// `min_distance` metres of the origin of {G} (its closest-point form degenerates there).
std::optional<Eigen::Vector3d> plane_in_global(const Eigen::Matrix3d& R_GtoI,
                                               const Eigen::Vector3d& p_IinG,
                                               const Eigen::Matrix3d& R_ItoC,
                                               const Eigen::Vector3d& p_IinC,
                                               const Eigen::Vector3d& Pi_C, double min_distance = 0.05);

}  // namespace pgdvio
