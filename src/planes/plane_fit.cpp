#include "pgdvio/planes/plane_fit.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pgdvio {

Eigen::Matrix3d PlaneSums::sum_outer() const {
  Eigen::Matrix3d m;
  m << sxx, sxy, sxz, sxy, syy, syz, sxz, syz, szz;
  return m;
}

Eigen::Matrix3d PlaneSums::covariance() const {
  const Eigen::Vector3d mu = mean();
  return sum_outer() / n - mu * mu.transpose();
}

bool smallest_eigenpair(const Eigen::Matrix3d& a, double* lambda, Eigen::Vector3d* v) {
  // Characteristic cubic in the shifted matrix B = (A − qI)/p, whose eigenvalues are 2cos(φ + 2πk/3).
  const double q = a.trace() / 3.0;
  const Eigen::Matrix3d b = a - q * Eigen::Matrix3d::Identity();
  const double p2 = (b(0, 0) * b(0, 0) + b(1, 1) * b(1, 1) + b(2, 2) * b(2, 2) +
                     2.0 * (b(0, 1) * b(0, 1) + b(0, 2) * b(0, 2) + b(1, 2) * b(1, 2))) / 6.0;
  const double p = std::sqrt(p2);
  if (!(p > 1e-14 * std::max(std::abs(q), 1e-300))) return false;  // isotropic: no direction
  const double r = std::clamp((b / p).determinant() / 2.0, -1.0, 1.0);
  const double phi = std::acos(r) / 3.0;
  const double lam = q + 2.0 * p * std::cos(phi + 2.0 * std::numbers::pi / 3.0);
  // The eigenvector is orthogonal to the rows of A − λI: take the best-conditioned cross product.
  const Eigen::Matrix3d m = a - lam * Eigen::Matrix3d::Identity();
  const Eigen::Vector3d r0 = m.row(0), r1 = m.row(1), r2 = m.row(2);
  const Eigen::Vector3d c[3] = {r0.cross(r1), r0.cross(r2), r1.cross(r2)};
  int best = 0;
  double best_n2 = c[0].squaredNorm();
  for (int i = 1; i < 3; ++i) {
    const double n2 = c[i].squaredNorm();
    if (n2 > best_n2) best_n2 = n2, best = i;
  }
  // λ_min must be a simple root: a repeated one (collinear points) leaves the direction free.
  // Near a repeated root the trigonometric form is accurate to ~√ε·p only, hence the margin.
  const double lam_max = q + 2.0 * p * std::cos(phi);
  const double lam_mid = 3.0 * q - lam_max - lam;
  if (!(lam_mid - lam > 1e-6 * (lam_max - lam)) || !(best_n2 > 0.0)) return false;
  *lambda = lam;
  *v = c[best] / std::sqrt(best_n2);
  return true;
}

PlaneFit fit_plane(const PlaneSums& s) {
  PlaneFit f;
  if (s.n < 3.0) return f;
  const Eigen::Vector3d mu = s.mean();
  double lam = 0.0;
  Eigen::Vector3d nrm;
  if (!smallest_eigenpair(s.covariance(), &lam, &nrm)) return f;
  double d = nrm.dot(mu);
  if (d < 0.0) nrm = -nrm, d = -d;  // n·x = d with d ≥ 0 (docs/conventions.md)
  f.normal = nrm;
  f.d = d;
  f.mse = std::max(lam, 0.0);
  f.valid = true;
  return f;
}

}  // namespace pgdvio
