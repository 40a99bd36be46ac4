#include "pgdvio/core/so3.hpp"

#include <Eigen/SVD>
#include <cmath>

namespace pgdvio {

Mat3 skew(const Vec3& v) {
  Mat3 S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

Mat3 exp_so3(const Vec3& w) {
  const double theta2 = w.squaredNorm();
  const Mat3 W = skew(w);
  if (theta2 < 1e-12) {
    // Second-order Taylor expansion keeps exp∘log exact to double precision near zero.
    return Mat3::Identity() + W + 0.5 * W * W;
  }
  const double theta = std::sqrt(theta2);
  return Mat3::Identity() + (std::sin(theta) / theta) * W +
         ((1.0 - std::cos(theta)) / theta2) * W * W;
}

Vec3 log_so3(const Mat3& R) {
  const Vec3 vee(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  // atan2 keeps the angle well conditioned everywhere, unlike acos near 0 and π.
  const double sin_theta = 0.5 * vee.norm();
  const double cos_theta = 0.5 * (R.trace() - 1.0);
  const double theta = std::atan2(sin_theta, cos_theta);
  if (theta < 1e-6) return 0.5 * (1.0 + theta * theta / 6.0) * vee;  // θ/sin θ ≈ 1 + θ²/6
  if (sin_theta < 1e-9) {
    // At π the antisymmetric part vanishes: recover the axis from R + I = 2 a aᵀ.
    const Mat3 B = 0.5 * (R + Mat3::Identity());
    int k = 0;
    B.diagonal().maxCoeff(&k);
    Vec3 axis = B.col(k) / std::sqrt(std::max(B(k, k), 1e-300));
    if (axis.dot(vee) < 0.0) axis = -axis;
    return theta * axis.normalized();
  }
  return (theta / (2.0 * sin_theta)) * vee;
}

Mat3 right_jacobian_so3(const Vec3& w) {
  const double theta2 = w.squaredNorm();
  const Mat3 W = skew(w);
  if (theta2 < 1e-10) return Mat3::Identity() - 0.5 * W + (1.0 / 6.0) * W * W;
  const double theta = std::sqrt(theta2);
  return Mat3::Identity() - ((1.0 - std::cos(theta)) / theta2) * W +
         ((theta - std::sin(theta)) / (theta2 * theta)) * W * W;
}

Mat3 left_jacobian_so3(const Vec3& w) { return right_jacobian_so3(-w); }

Mat3 orthonormalize(const Mat3& R) {
  Eigen::JacobiSVD<Mat3> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 out = svd.matrixU() * svd.matrixV().transpose();
  if (out.determinant() < 0.0) {
    Mat3 U = svd.matrixU();
    U.col(2) = -U.col(2);
    out = U * svd.matrixV().transpose();
  }
  return out;
}

}  // namespace pgdvio
