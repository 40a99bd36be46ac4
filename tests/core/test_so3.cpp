#include <gtest/gtest.h>

#include <random>

#include "pgdvio/core/so3.hpp"

namespace pgdvio {
namespace {

Vec3 random_vec(std::mt19937& rng, double scale) {
  std::normal_distribution<double> n(0.0, scale);
  return Vec3(n(rng), n(rng), n(rng));
}

TEST(So3, ExpLogRoundTripIncludingSmallAndNearPi) {
  std::mt19937 rng(7);
  for (int i = 0; i < 200; ++i) {
    Vec3 w = random_vec(rng, 1.0);
    if (w.norm() > 3.1) w *= 3.1 / w.norm();
    EXPECT_LT((log_so3(exp_so3(w)) - w).norm(), 1e-9) << w.transpose();
  }
  for (double s : {1e-12, 1e-8, 1e-5}) {
    const Vec3 w = Vec3(0.3, -0.5, 0.8).normalized() * s;
    EXPECT_LT((log_so3(exp_so3(w)) - w).norm(), 1e-15 + 1e-9 * s);
  }
  const Vec3 axis = Vec3(1, 2, 3).normalized();
  for (double th : {M_PI - 1e-3, M_PI - 1e-6, M_PI}) {
    const Vec3 w = axis * th;
    EXPECT_LT((exp_so3(log_so3(exp_so3(w))) - exp_so3(w)).norm(), 1e-9);
  }
}

TEST(So3, ExpIsOrthonormalAndSkewIsCross) {
  std::mt19937 rng(3);
  for (int i = 0; i < 50; ++i) {
    const Vec3 w = random_vec(rng, 1.0), v = random_vec(rng, 1.0);
    const Mat3 R = exp_so3(w);
    EXPECT_LT((R * R.transpose() - Mat3::Identity()).norm(), 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    EXPECT_LT((skew(w) * v - w.cross(v)).norm(), 1e-14);
  }
}

TEST(So3, RightJacobianMatchesNumericalDifferentiation) {
  std::mt19937 rng(11);
  for (int i = 0; i < 20; ++i) {
    const Vec3 w = random_vec(rng, 0.8);
    const Mat3 Jr = right_jacobian_so3(w);
    Mat3 numeric;
    const double h = 1e-6;
    for (int k = 0; k < 3; ++k) {
      Vec3 d = Vec3::Zero();
      d(k) = h;
      numeric.col(k) = log_so3(exp_so3(w).transpose() * exp_so3(w + d)) / h;
    }
    EXPECT_LT((Jr - numeric).norm(), 1e-5);
    EXPECT_LT((left_jacobian_so3(w) - exp_so3(w) * Jr).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace pgdvio
