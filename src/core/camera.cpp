#include "pgdvio/core/camera.hpp"

#include <Eigen/LU>

namespace pgdvio {

CameraModel::Intrinsics CameraModel::intrinsics() const {
  Intrinsics l;
  l << fx, fy, cx, cy, k1, k2, p1, p2;
  return l;
}

void CameraModel::set_intrinsics(const Intrinsics& l) {
  fx = l(0);
  fy = l(1);
  cx = l(2);
  cy = l(3);
  k1 = l(4);
  k2 = l(5);
  p1 = l(6);
  p2 = l(7);
}

Eigen::Vector2d CameraModel::distort_and_project(const Eigen::Vector2d& uv) const {
  return distort_and_project(uv, nullptr, nullptr);
}

Eigen::Vector2d CameraModel::distort_and_project(
    const Eigen::Vector2d& uv, Eigen::Matrix2d* d_pix_d_norm,
    Eigen::Matrix<double, 2, kNumIntrinsics>* d_pix_d_lambda) const {
  const double x = uv.x(), y = uv.y();
  const double r2 = x * x + y * y;
  const double r4 = r2 * r2;
  const double radial = 1.0 + k1 * r2 + k2 * r4;
  const double xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
  const double yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
  if (d_pix_d_norm) {
    const double dradial_dx = (2.0 * k1 + 4.0 * k2 * r2) * x;
    const double dradial_dy = (2.0 * k1 + 4.0 * k2 * r2) * y;
    const double dxd_dx = radial + x * dradial_dx + 2.0 * p1 * y + 6.0 * p2 * x;
    const double dxd_dy = x * dradial_dy + 2.0 * p1 * x + 2.0 * p2 * y;
    const double dyd_dx = y * dradial_dx + 2.0 * p1 * x + 2.0 * p2 * y;
    const double dyd_dy = radial + y * dradial_dy + 6.0 * p1 * y + 2.0 * p2 * x;
    *d_pix_d_norm << fx * dxd_dx, fx * dxd_dy, fy * dyd_dx, fy * dyd_dy;
  }
  if (d_pix_d_lambda) {
    d_pix_d_lambda->setZero();
    (*d_pix_d_lambda)(0, 0) = xd;
    (*d_pix_d_lambda)(0, 2) = 1.0;
    (*d_pix_d_lambda)(0, 4) = fx * x * r2;
    (*d_pix_d_lambda)(0, 5) = fx * x * r4;
    (*d_pix_d_lambda)(0, 6) = fx * 2.0 * x * y;
    (*d_pix_d_lambda)(0, 7) = fx * (r2 + 2.0 * x * x);
    (*d_pix_d_lambda)(1, 1) = yd;
    (*d_pix_d_lambda)(1, 3) = 1.0;
    (*d_pix_d_lambda)(1, 4) = fy * y * r2;
    (*d_pix_d_lambda)(1, 5) = fy * y * r4;
    (*d_pix_d_lambda)(1, 6) = fy * (r2 + 2.0 * y * y);
    (*d_pix_d_lambda)(1, 7) = fy * 2.0 * x * y;
  }
  return {fx * xd + cx, fy * yd + cy};
}

Eigen::Vector2d CameraModel::undistort(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d target((pixel.x() - cx) / fx, (pixel.y() - cy) / fy);
  if (!has_distortion()) return target;
  // Gauss-Newton on the forward model; converges in a few steps for realistic lenses.
  Eigen::Vector2d uv = target;
  for (int it = 0; it < 20; ++it) {
    Eigen::Matrix2d J;
    const Eigen::Vector2d pix = distort_and_project(uv, &J, nullptr);
    const Eigen::Vector2d r = pix - pixel;
    if (r.squaredNorm() < 1e-20) break;
    uv -= J.lu().solve(r);
  }
  return uv;
}

std::optional<Eigen::Vector2d> CameraModel::project(const Eigen::Vector3d& p, double min_depth) const {
  if (p.z() <= min_depth) return std::nullopt;
  return distort_and_project(Eigen::Vector2d(p.x() / p.z(), p.y() / p.z()));
}

Eigen::Vector3d CameraModel::unproject(const Eigen::Vector2d& pixel, double depth_z) const {
  const Eigen::Vector2d uv = undistort(pixel);
  return {uv.x() * depth_z, uv.y() * depth_z, depth_z};
}

}  // namespace pgdvio
