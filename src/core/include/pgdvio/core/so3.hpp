#pragma once
// SO(3) helpers. Rotation convention (docs/conventions.md): R_AtoB rotates vectors from {A} to
// {B}. The orientation error is a right perturbation in the body frame,
//   R_ItoG = R̂_ItoG · Exp(δθ)   <=>   R_GtoI = Exp(−δθ) · R̂_GtoI,
// the same error OpenVINS' JPL quaternion uses, so its derivations carry over.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace pgdvio {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// [v]×: skew(v) * w == v.cross(w).
Mat3 skew(const Vec3& v);

/// Exponential map so(3) -> SO(3) (Rodrigues), exact near zero.
Mat3 exp_so3(const Vec3& w);

/// Logarithm SO(3) -> so(3); the angle is in [0, π].
Vec3 log_so3(const Mat3& R);

/// Right Jacobian Jr(w): Exp(w + δ) ≈ Exp(w) Exp(Jr(w) δ).
Mat3 right_jacobian_so3(const Vec3& w);

/// Left Jacobian Jl(w) = Jr(−w): Exp(w + δ) ≈ Exp(Jl(w) δ) Exp(w).
Mat3 left_jacobian_so3(const Vec3& w);

/// Projects a nearly-orthonormal matrix onto SO(3) (for numerical hygiene).
Mat3 orthonormalize(const Mat3& R);

/// Hamilton quaternion (Eigen, TUM order x y z w in files) <-> rotation matrix.
inline Mat3 quat_to_rot(const Eigen::Quaterniond& q) { return q.normalized().toRotationMatrix(); }
inline Eigen::Quaterniond rot_to_quat(const Mat3& R) { return Eigen::Quaterniond(R).normalized(); }

}  // namespace pgdvio
