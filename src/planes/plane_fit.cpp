#include "pgdvio/planes/plane_fit.hpp"

#include <algorithm>
#include <cmath>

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
  // Characteristic cubic f(λ) = λ³ − c2 λ² + c1 λ − c0 = Π(λ − λi) of the (PSD) matrix. Below
  // its smallest root f is increasing and concave, so Newton's method started below λ_min climbs
  // to it without overshooting. The start c0/c1 = λ1λ2λ3/(λ1λ2 + λ1λ3 + λ2λ3) ≤ λ1 is already
  // within a factor 1 + λ1/λ2 of it for a plane-like scatter: one or two steps reach full
  // precision, with no trigonometric calls and no √ε loss near repeated roots.
  const double c2 = a.trace();
  const double c1 = a(0, 0) * a(1, 1) + a(0, 0) * a(2, 2) + a(1, 1) * a(2, 2) - a(0, 1) * a(0, 1) -
                    a(0, 2) * a(0, 2) - a(1, 2) * a(1, 2);
  const double c0 = a.determinant();
  if (!(c2 > 0.0)) return false;
  double lam = c1 > 0.0 ? std::max(c0 / c1, 0.0) : 0.0;
  for (int it = 0; it < 50; ++it) {
    const double f = ((lam - c2) * lam + c1) * lam - c0;
    const double df = (3.0 * lam - 2.0 * c2) * lam + c1;
    if (!(df > 0.0)) break;  // at a repeated root (or rounding past it): stop here
    const double step = -f / df;
    lam += step;
    if (!(std::abs(step) > 1e-15 * c2)) break;
  }
  // The other two roots from their sum and product; λ_min must be a simple root, else the
  // direction is free (collinear points).
  const double sum = c2 - lam, prod = c1 - lam * sum;
  const double disc = std::sqrt(std::max(sum * sum - 4.0 * prod, 0.0));
  const double lam_mid = 0.5 * (sum - disc), lam_max = 0.5 * (sum + disc);
  if (!(lam_mid - lam > 1e-6 * (lam_max - lam))) return false;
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
  if (!(best_n2 > 0.0)) return false;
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
