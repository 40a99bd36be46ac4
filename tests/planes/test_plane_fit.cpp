// Plane fit from sums, the closed-form smallest eigenpair, and the (n, d) covariance.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "pgdvio/planes/plane_extractor.hpp"
#include "pgdvio/planes/plane_fit.hpp"

namespace pgdvio {
namespace {

TEST(PlaneFit, SmallestEigenpairMatchesEigenSolver) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix3d a;
    for (int i = 0; i < 9; ++i) a(i / 3, i % 3) = g(rng);
    // Scatter-like: A = MᵀM with one small singular value (a thin, plane-like point cloud).
    a = a.transpose() * Eigen::Vector3d(1.0, 0.3, 1e-3 * (trial % 5 + 1)).asDiagonal() * a;
    a = 0.5 * (a + a.transpose());
    double lam;
    Eigen::Vector3d v;
    ASSERT_TRUE(smallest_eigenpair(a, &lam, &v));
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(a);
    EXPECT_NEAR(lam, es.eigenvalues()(0), 1e-12 * es.eigenvalues()(2));
    EXPECT_NEAR(std::abs(v.dot(es.eigenvectors().col(0))), 1.0, 1e-9);
  }
}

TEST(PlaneFit, ExactPointsGiveThePlaneAndOrientation) {
  const Eigen::Vector3d n = Eigen::Vector3d(0.2, -0.3, 0.9).normalized();
  const double d = 2.5;
  const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
  PlaneSums s;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) {
      const Eigen::Vector3d p = n * d + (0.05 * i - 0.5) * u + (0.03 * j - 0.3) * v;
      s.add_point(p.x(), p.y(), p.z());
    }
  const PlaneFit f = fit_plane(s);
  ASSERT_TRUE(f.valid);
  EXPECT_NEAR(f.normal.dot(n), 1.0, 1e-12);  // oriented so that d ≥ 0
  EXPECT_NEAR(f.d, d, 1e-10);
  EXPECT_NEAR(f.mse, 0.0, 1e-12);
  PlaneSums line;  // collinear points: no plane
  for (int i = 0; i < 10; ++i) line.add_point(0.1 * i, 0.2 * i, 1.0 + 0.1 * i);
  EXPECT_FALSE(fit_plane(line).valid);
  EXPECT_FALSE(fit_plane(PlaneSums{}).valid);
}

TEST(PlaneFit, CovarianceIsConsistentWithTheScatterOfFits) {
  // Seeded Monte Carlo: points on a 1.2 m x 0.8 m patch with noise σ along the normal; the
  // normalized estimation error squared of (n, d) over the 3 free directions averages 3.
  const Eigen::Vector3d n = Eigen::Vector3d(0.1, 0.4, 0.9).normalized();
  const double d = 2.0, sigma = 0.01;
  const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> uu(-0.6, 0.6), vv(-0.4, 0.4);
  std::normal_distribution<double> g(0.0, sigma);
  const Eigen::Vector3d shift(0.3, 0.0, 0.0);  // the patch is not centred on Π
  const double d_true = d + n.dot(shift);
  const int trials = 400;
  double nees = 0.0;
  for (int t = 0; t < trials; ++t) {
    PlaneSums s;
    for (int i = 0; i < 300; ++i) {
      const Eigen::Vector3d p = n * (d + g(rng)) + uu(rng) * u + vv(rng) * v + shift;
      s.add_point(p.x(), p.y(), p.z());
    }
    const PlaneFit f = fit_plane(s);
    ASSERT_TRUE(f.valid);
    const Eigen::Matrix4d cov = plane_covariance(s, f.normal, sigma * sigma);
    // Error in the fit's tangent coordinates (δn ⊥ n̂ to first order, δd).
    const Eigen::Vector3d tu = f.normal.unitOrthogonal(), tv = f.normal.cross(tu);
    Eigen::Matrix<double, 4, 3> b = Eigen::Matrix<double, 4, 3>::Zero();
    b.block<3, 1>(0, 0) = tu;
    b.block<3, 1>(0, 1) = tv;
    b(3, 2) = 1.0;
    Eigen::Vector4d e;
    e << n - f.normal, d_true - f.d;
    const Eigen::Vector3d phi = b.transpose() * e;
    const Eigen::Matrix3d c3 = b.transpose() * cov * b;
    nees += phi.dot(c3.ldlt().solve(phi));
    EXPECT_LT((cov - cov.transpose()).norm(), 1e-15);
    EXPECT_LT(std::abs((cov * Eigen::Vector4d(f.normal.x(), f.normal.y(), f.normal.z(), 0.0)).norm()),
              1e-9 * cov.norm());  // no variance along n (unit norm)
  }
  nees /= trials;
  // 400 χ²(3) draws: mean 3, standard error √(6/400) ≈ 0.12.
  EXPECT_GT(nees, 2.6);
  EXPECT_LT(nees, 3.4);
}

}  // namespace
}  // namespace pgdvio
