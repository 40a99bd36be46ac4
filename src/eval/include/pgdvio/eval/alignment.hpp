#pragma once
// Rigid / similarity alignment of an estimated trajectory to ground truth.
#include <optional>
#include <vector>

#include "pgdvio/core/so3.hpp"

namespace pgdvio {

/// x_dst = s · R · x_src + t.
struct Similarity3 {
  Mat3 R = Mat3::Identity();  ///< rotation, src world to dst world
  Vec3 t = Vec3::Zero();      ///< m
  double s = 1.0;             ///< scale, 1 for rigid fits

  Vec3 apply(const Vec3& x) const { return s * (R * x) + t; }
};

/// Least-squares similarity (with_scale) or rigid transform mapping src onto dst (Umeyama 1991,
/// "Least-squares estimation of transformation parameters between two point patterns"). Returns
/// nullopt when the points do not fix the rotation (fewer than 2 non-zero singular values of the
/// cross-covariance) or the sizes differ.
std::optional<Similarity3> umeyama_alignment(const std::vector<Vec3>& src, const std::vector<Vec3>& dst,
                                             bool with_scale);

/// The 4-DoF fit VIO is judged by: a rotation about the gravity axis z of both worlds (yaw) and a
/// translation; roll and pitch are observable for VIO, so they are not fitted away. Returns nullopt
/// for empty or unequal inputs.
std::optional<Similarity3> posyaw_alignment(const std::vector<Vec3>& src, const std::vector<Vec3>& dst);

}  // namespace pgdvio
