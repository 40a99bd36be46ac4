// Plane fit from sums, the closed-form smallest eigenpair, and the (n, d) covariance.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstring>
#include <functional>
#include <queue>
#include <random>

#include "pgdvio/planes/plane_extractor.hpp"
#include "pgdvio/planes/plane_extractor_heap.hpp"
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

bool same_bits(const PlaneFit& a, const PlaneFit& b) {
  return a.valid == b.valid && std::memcmp(a.normal.data(), b.normal.data(), sizeof(double) * 3) == 0 &&
         std::memcmp(&a.d, &b.d, sizeof a.d) == 0 && std::memcmp(&a.mse, &b.mse, sizeof a.mse) == 0;
}

TEST(PlaneFit, SeveralAtOnceGiveTheSameBitsAsOneByOne) {
  // fit_planes() steps several Newton iterations side by side; each must end where fit_plane()
  // ends, to the bit: noisy patches of every thickness, exact ones, lines, too few points, and
  // counts that leave a partial group of lanes.
  std::mt19937 rng(23);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<PlaneSums> sums;
  for (int k = 0; k < 203; ++k) {
    PlaneSums s;
    const Eigen::Vector3d n = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    const Eigen::Vector3d a = n.unitOrthogonal(), b = n.cross(a);
    const double thick = k % 7 == 0 ? 0.0 : std::pow(10.0, -1.0 - 4.0 * u01(rng));
    const int pts = k % 11 == 0 ? 2 : 100;
    for (int i = 0; i < pts; ++i) {
      const double x = u01(rng) - 0.5, y = k % 13 == 0 ? 0.0 : u01(rng) - 0.5;  // every 13th a line
      const Eigen::Vector3d p = 2.0 * n + 0.2 * x * a + 0.2 * y * b + thick * g(rng) * n;
      s.add_point(p.x(), p.y(), p.z());
    }
    sums.push_back(s);
  }
  for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{3}, std::size_t{4}, std::size_t{5}, sums.size()}) {
    std::vector<const PlaneSums*> ptr;
    for (std::size_t i = 0; i < n; ++i) ptr.push_back(&sums[i]);
    std::vector<PlaneFit> out(n);
    fit_planes(ptr.data(), n, out.data());
    int valid = 0;
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_TRUE(same_bits(out[i], fit_plane(sums[i]))) << "set " << i << " of " << n;
      valid += out[i].valid;
    }
    if (n == sums.size()) {
      EXPECT_GT(valid, 150);  // mostly real planes, not only degenerate input
    }
  }
}

TEST(NodeHeap, PopsInTheOrderOfLibstdcxxPriorityQueue) {
  // The clustering's result depends on which of equal-MSE nodes comes first. The heap must pop
  // best-first, and (where the order was defined by libstdc++'s std::priority_queue with
  // std::greater, which the clustering used before) in that same order, ties included.
  struct Item {
    double mse;
    int node, version;
    bool operator>(const Item& o) const { return mse > o.mse; }
  };
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    std::uniform_int_distribution<int> level(0, trial % 2 == 0 ? 3 : 1000);  // many ties, or few
    std::uniform_int_distribution<int> op(0, 2);
    NodeHeap heap;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> ref;
    int next = 0;
    for (int step = 0; step < 3000; ++step) {
      if (ref.empty() || op(rng) != 0) {  // pushes twice as often as pops, then drains
        const double m = step < 2500 ? 1e-4 * level(rng) : 0.0;
        heap.push({m, next, step});
        ref.push({m, next, step});
        ++next;
        continue;
      }
      ASSERT_FALSE(heap.empty());
      const NodeHeapItem a = heap.top();
      heap.pop();
#if defined(__GLIBCXX__)
      const Item b = ref.top();
      ASSERT_EQ(a.node, b.node) << "trial " << trial << " step " << step;
      ASSERT_EQ(a.version, b.version);
      ASSERT_EQ(a.mse, b.mse);
#endif
      ref.pop();
    }
    ASSERT_EQ(heap.size(), ref.size());
    double last = -1.0;
    while (!heap.empty()) {  // and best first
      EXPECT_GE(heap.top().mse, last);
      last = heap.top().mse;
      heap.pop();
    }
  }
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
