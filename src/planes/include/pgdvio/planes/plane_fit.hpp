#pragma once
// Incremental plane fitting from first and second moments of a point set (Feng et al., ICRA 2014,
// Sec. III): a node of the AHC graph keeps N, Σp and Σppᵀ, so merging two nodes adds their sums
// (O(1)) and the least-squares plane (minimum of Σ (n·p − d)², Sec. III-E) follows from the
// smallest eigenpair of the 3x3 scatter matrix.
#include <Eigen/Core>
#include <cstddef>
#include <Eigen/Geometry>

namespace pgdvio {

/// Sums of a point set in {C}: count, Σp, the upper triangle of Σppᵀ, Σz³ (for the area) and
/// Σz⁴ (for the depth-dependent tolerance).
struct PlaneSums {
  double n = 0.0;                                          ///< number of points
  double sx = 0.0, sy = 0.0, sz = 0.0;                     ///< Σp, m
  double sxx = 0.0, sxy = 0.0, sxz = 0.0;                  ///< Σppᵀ, m²
  double syy = 0.0, syz = 0.0, szz = 0.0;                  ///< Σppᵀ, m²
  double szzz = 0.0;                                       ///< Σz³, m³
  double szzzz = 0.0;                                      ///< Σz⁴, m⁴

  void add_point(double x, double y, double z) {
    n += 1.0;
    sx += x; sy += y; sz += z;
    sxx += x * x; sxy += x * y; sxz += x * z;
    syy += y * y; syz += y * z; szz += z * z;
    const double z2 = z * z;
    szzz += z2 * z;
    szzzz += z2 * z2;
  }
  PlaneSums& operator+=(const PlaneSums& o) {
    n += o.n;
    sx += o.sx; sy += o.sy; sz += o.sz;
    sxx += o.sxx; sxy += o.sxy; sxz += o.sxz;
    syy += o.syy; syz += o.syz; szz += o.szz;
    szzz += o.szzz;
    szzzz += o.szzzz;
    return *this;
  }
  friend PlaneSums operator+(PlaneSums a, const PlaneSums& b) { return a += b; }

  Eigen::Vector3d sum() const { return {sx, sy, sz}; }
  Eigen::Matrix3d sum_outer() const;   ///< Σppᵀ
  Eigen::Vector3d mean() const { return sum() / n; }
  Eigen::Matrix3d covariance() const;  ///< Σ (p−μ)(p−μ)ᵀ / N
};

/// Least-squares plane n·x = d of a point set; n is the eigenvector of the smallest eigenvalue
/// of the covariance, oriented so that d ≥ 0 (n points away from the origin of {C}).
struct PlaneFit {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit normal
  double d = 0.0;                                      ///< n·x = d on the plane, m, ≥ 0
  double mse = 0.0;  ///< mean squared point-to-plane distance (the smallest eigenvalue), m²
  bool valid = false;  ///< false when fewer than 3 points or the points are (nearly) collinear
};

PlaneFit fit_plane(const PlaneSums& s);

/// fit_plane() of n point sets (out[i] = fit_plane(*sums[i]), to the bit), several at a time so
/// that their iterations overlap: faster than one by one.
void fit_planes(const PlaneSums* const* sums, std::size_t n, PlaneFit* out);

/// Smallest eigenvalue and its unit eigenvector of a symmetric positive semi-definite 3x3 matrix
/// (Newton's method on the characteristic cubic from 0, then the widest cross product of the rows
/// of A − λI). Returns false when the eigenvector is not determined (λ_min repeated).
bool smallest_eigenpair(const Eigen::Matrix3d& a, double* lambda, Eigen::Vector3d* v);

}  // namespace pgdvio
