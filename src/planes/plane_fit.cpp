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

namespace {

/// The characteristic cubic f(λ) = λ³ − c2 λ² + c1 λ − c0 = Π(λ − λi) of a 3x3 matrix, and the
/// Newton iterate λ on it.
struct Cubic {
  double c2, c1, c0;
  double lam;
};

/// The cubic of `a` and the start of the iteration; false when the trace is not positive.
bool cubic_of(const Eigen::Matrix3d& a, Cubic* q) {
  // Characteristic cubic f(λ) = λ³ − c2 λ² + c1 λ − c0 = Π(λ − λi) of the (PSD) matrix. Below
  // its smallest root f is increasing and concave, so Newton's method started below λ_min climbs
  // to it without overshooting. The start c0/c1 = λ1λ2λ3/(λ1λ2 + λ1λ3 + λ2λ3) ≤ λ1 is already
  // within a factor 1 + λ1/λ2 of it for a plane-like scatter: a few steps reach full
  // precision, with no trigonometric calls and no √ε loss near repeated roots.
  q->c2 = a.trace();
  q->c1 = a(0, 0) * a(1, 1) + a(0, 0) * a(2, 2) + a(1, 1) * a(2, 2) - a(0, 1) * a(0, 1) -
          a(0, 2) * a(0, 2) - a(1, 2) * a(1, 2);
  q->c0 = a.determinant();
  if (!(q->c2 > 0.0)) return false;
  q->lam = q->c1 > 0.0 ? std::max(q->c0 / q->c1, 0.0) : 0.0;
  return true;
}

/// One Newton step on the cubic; false once the iteration has to stop (converged, or at a
/// repeated root or rounding past it).
inline bool newton_step(Cubic& q) {
  const double f = ((q.lam - q.c2) * q.lam + q.c1) * q.lam - q.c0;
  const double df = (3.0 * q.lam - 2.0 * q.c2) * q.lam + q.c1;
  if (!(df > 0.0)) return false;
  const double step = -f / df;
  q.lam += step;
  return std::abs(step) > 1e-15 * q.c2;
}

constexpr int kMaxNewtonSteps = 50;

/// The eigenvector of the converged λ (see smallest_eigenpair()).
bool eigenvector_of(const Eigen::Matrix3d& a, const Cubic& q, double* lambda, Eigen::Vector3d* v) {
  const double lam = q.lam;
  // The other two roots from their sum and product; λ_min must be a simple root, else the
  // direction is free (collinear points).
  const double sum = q.c2 - lam, prod = q.c1 - lam * sum;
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

/// The plane from the smallest eigenpair (λ, n) of the covariance of `s`.
PlaneFit plane_of(const PlaneSums& s, double lam, Eigen::Vector3d nrm) {
  PlaneFit f;
  double d = nrm.dot(s.mean());
  if (d < 0.0) nrm = -nrm, d = -d;  // n·x = d with d ≥ 0 (docs/conventions.md)
  f.normal = nrm;
  f.d = d;
  f.mse = std::max(lam, 0.0);
  f.valid = true;
  return f;
}

}  // namespace

bool smallest_eigenpair(const Eigen::Matrix3d& a, double* lambda, Eigen::Vector3d* v) {
  Cubic q;
  if (!cubic_of(a, &q)) return false;
  for (int it = 0; it < kMaxNewtonSteps && newton_step(q); ++it) {
  }
  return eigenvector_of(a, q, lambda, v);
}

PlaneFit fit_plane(const PlaneSums& s) {
  if (s.n < 3.0) return {};
  double lam = 0.0;
  Eigen::Vector3d nrm;
  if (!smallest_eigenpair(s.covariance(), &lam, &nrm)) return {};
  return plane_of(s, lam, nrm);
}

void fit_planes(const PlaneSums* const* sums, std::size_t n, PlaneFit* out) {
  // Each fit's Newton iteration is a chain of dependent operations (a division in each step):
  // kLanes fits step side by side, so that their chains overlap. A lane does the operations of
  // fit_plane() in the same order and stops where it would, so each result has the same bits.
  constexpr std::size_t kLanes = 4;
  for (std::size_t i0 = 0; i0 < n; i0 += kLanes) {
    const std::size_t m = std::min(kLanes, n - i0);
    Eigen::Matrix3d a[kLanes];
    Cubic q[kLanes];
    int steps[kLanes];
    bool run[kLanes], ok[kLanes];
    for (std::size_t j = 0; j < m; ++j) {
      const PlaneSums& s = *sums[i0 + j];
      out[i0 + j] = PlaneFit{};
      ok[j] = s.n >= 3.0;
      if (ok[j]) a[j] = s.covariance(), ok[j] = cubic_of(a[j], &q[j]);
      run[j] = ok[j], steps[j] = 0;
    }
    for (bool any = true; any;) {
      any = false;
      for (std::size_t j = 0; j < m; ++j) {
        if (!run[j]) continue;
        run[j] = newton_step(q[j]) && ++steps[j] < kMaxNewtonSteps;
        any |= run[j];
      }
    }
    for (std::size_t j = 0; j < m; ++j) {
      double lam = 0.0;
      Eigen::Vector3d nrm;
      if (ok[j] && eigenvector_of(a[j], q[j], &lam, &nrm)) out[i0 + j] = plane_of(*sums[i0 + j], lam, nrm);
    }
  }
}

}  // namespace pgdvio
