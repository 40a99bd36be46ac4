// Static initializer: gravity direction and gyro bias from a still window; refuses a moving start
// or a window that is too short, saying why.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "pgdvio/imu/static_initializer.hpp"

namespace pgdvio {
namespace {

std::deque<ImuSample> still_window(const Mat3& R_GtoI, const Vec3& bg, double seconds,
                                   double wobble, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::deque<ImuSample> buf;
  for (int i = 0; i <= static_cast<int>(seconds * 200); ++i) {
    ImuSample s;
    s.t = seconds_to_ns(i / 200.0);
    s.gyro = bg + 1e-3 * Vec3(n(rng), n(rng), n(rng));
    s.accel = R_GtoI * Vec3(0, 0, 9.81) + 0.02 * Vec3(n(rng), n(rng), n(rng)) +
              wobble * std::sin(i * 0.2) * Vec3(1, -1, 0.5);
    buf.push_back(s);
  }
  return buf;
}

TEST(StaticInitializer, RecoversTiltAndGyroBias) {
  const Mat3 R_GtoI = exp_so3(Vec3(0.2, -0.3, 0.7));
  const Vec3 bg(0.01, -0.02, 0.005);
  const auto buf = still_window(R_GtoI, bg, 2.0, 0.0, 1);
  const InitAttempt a = try_static_init(buf, seconds_to_ns(2.0), 9.81, ImuNoise{}, StaticInitOptions{});
  ASSERT_TRUE(a.init.has_value()) << a.reason;
  // Gravity direction agrees (yaw is free): the {G} z-axis in {I}.
  const Vec3 z_true = R_GtoI.col(2), z_est = a.init->x.R_GtoI.col(2);
  EXPECT_LT(std::acos(std::min(1.0, z_true.dot(z_est))), 2e-3);
  EXPECT_LT((a.init->x.bg - bg).norm(), 3e-4);
  EXPECT_EQ(a.init->x.v_IinG, Vec3::Zero());
  EXPECT_EQ(a.init->x.t, seconds_to_ns(2.0));
  // The estimated orientation reproduces the mean specific force as gravity.
  EXPECT_LT((a.init->x.R_GtoI * Vec3(0, 0, 9.81) - R_GtoI * Vec3(0, 0, 9.81)).norm(), 0.02);
  const Eigen::SelfAdjointEigenSolver<Mat15> es(a.init->P);
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
}

TEST(StaticInitializer, SaysWhyItCannotStart) {
  const auto moving = still_window(Mat3::Identity(), Vec3::Zero(), 2.0, 1.0, 2);
  const InitAttempt a = try_static_init(moving, seconds_to_ns(2.0), 9.81, ImuNoise{}, StaticInitOptions{});
  EXPECT_FALSE(a.init.has_value());
  EXPECT_TRUE(a.moving);
  EXPECT_NE(a.reason.find("not still"), std::string::npos) << a.reason;

  const auto shortw = still_window(Mat3::Identity(), Vec3::Zero(), 0.3, 0.0, 3);
  const InitAttempt b = try_static_init(shortw, seconds_to_ns(0.3), 9.81, ImuNoise{}, StaticInitOptions{});
  EXPECT_FALSE(b.init.has_value());
  EXPECT_FALSE(b.moving);
  EXPECT_NE(b.reason.find("waiting"), std::string::npos) << b.reason;
}

}  // namespace
}  // namespace pgdvio
