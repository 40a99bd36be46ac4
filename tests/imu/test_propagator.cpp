// Propagation: Φ against numerical differentiation of the mean propagation (with the state's own
// retraction), Q symmetric PSD and equal to the closed form where one exists, interpolation.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "pgdvio/imu/propagator.hpp"

namespace pgdvio {
namespace {

/// A rotating, accelerating body sampled at 200 Hz over [0, 1.2] s.
Propagator make_propagator(const ImuNoise& noise) {
  Propagator p(noise, 9.81);
  for (int i = 0; i <= 240; ++i) {
    const double t = 0.005 * i;
    ImuSample s;
    s.t = seconds_to_ns(t);
    s.gyro = Vec3(0.3 * std::sin(2 * t), -0.5 + 0.2 * t, 0.8 * std::cos(3 * t));
    s.accel = Vec3(1.0 + std::sin(t), 9.81 * 0.3 - 0.5 * t, 9.0 + 0.4 * std::cos(5 * t));
    p.feed(s);
  }
  return p;
}

ImuState start_state() {
  ImuState x;
  x.t = seconds_to_ns(0.0123);  // not on a sample: exercises interpolation at both ends
  x.R_GtoI = exp_so3(Vec3(0.3, -0.2, 1.0));
  x.p_IinG = Vec3(1, 2, 3);
  x.v_IinG = Vec3(0.5, -0.3, 0.1);
  x.bg = Vec3(0.01, -0.02, 0.015);
  x.ba = Vec3(0.1, -0.05, 0.08);
  return x;
}

TEST(Propagator, TransitionMatchesNumericalDerivative) {
  const Propagator prop = make_propagator(ImuNoise{});
  const ImuState x = start_state();
  const Timestamp t_end = seconds_to_ns(0.8567);
  const auto base = prop.propagate(x, t_end);
  ASSERT_TRUE(base.has_value());
  Mat15 numeric;
  const double eps = 1e-6;
  for (int i = 0; i < 15; ++i) {
    Vec15 d = Vec15::Zero();
    d(i) = eps;
    const auto plus = prop.predict(retract(x, d), t_end);
    const auto minus = prop.predict(retract(x, -d), t_end);
    numeric.col(i) = (local(base->x, *plus) - local(base->x, *minus)) / (2 * eps);
  }
  EXPECT_LT((numeric - base->Phi).cwiseAbs().maxCoeff(), 1e-6) << "analytic\n"
                                                               << base->Phi << "\nnumeric\n"
                                                               << numeric;
}

TEST(Propagator, NoiseIsSymmetricPsd) {
  const Propagator prop = make_propagator(ImuNoise{});
  const auto r = prop.propagate(start_state(), seconds_to_ns(1.1));
  ASSERT_TRUE(r.has_value());
  EXPECT_LT((r->Q - r->Q.transpose()).cwiseAbs().maxCoeff(), 1e-18);
  const Eigen::SelfAdjointEigenSolver<Mat15> es(r->Q);
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
}

// With no rotation and no specific force (free fall) the orientation noise has the closed form
// σ_g² T + σ_wg² T³/3 and the bias blocks σ_w² T.
TEST(Propagator, NoiseMatchesClosedFormInFreeFall) {
  ImuNoise n;
  Propagator prop(n, 9.81);
  for (int i = 0; i <= 200; ++i) prop.feed(ImuSample{seconds_to_ns(0.005 * i), Vec3::Zero(), Vec3::Zero()});
  ImuState x;
  const auto r = prop.propagate(x, seconds_to_ns(1.0));
  ASSERT_TRUE(r.has_value());
  const double T = 1.0;
  const double var_th = n.gyro_noise * n.gyro_noise * T + n.gyro_walk * n.gyro_walk * T * T * T / 3;
  EXPECT_NEAR(r->Q(0, 0), var_th, 1e-12 * var_th + 1e-20);
  EXPECT_NEAR(r->Q(9, 9), n.gyro_walk * n.gyro_walk * T, 1e-20);
  EXPECT_NEAR(r->Q(12, 12), n.accel_walk * n.accel_walk * T, 1e-18);
  // Velocity: σ_a² T + σ_wa² T³/3; position: σ_a² T³/3 + σ_wa² T⁵/20.
  const double sa2 = n.accel_noise * n.accel_noise, swa2 = n.accel_walk * n.accel_walk;
  EXPECT_NEAR(r->Q(6, 6), sa2 * T + swa2 * T * T * T / 3, 1e-12);
  EXPECT_NEAR(r->Q(3, 3), sa2 * T * T * T / 3 + swa2 / 20, 1e-12);
  // Free fall: p = ½ g t².
  EXPECT_NEAR(r->x.p_IinG.z(), -0.5 * 9.81, 1e-12);
}

TEST(Propagator, InterpolatesAndRefusesOutsideBuffer) {
  Propagator prop(ImuNoise{}, 9.81);
  prop.feed(ImuSample{0, Vec3(0, 0, 1), Vec3(1, 0, 0)});
  prop.feed(ImuSample{10, Vec3(0, 0, 3), Vec3(3, 0, 0)});
  const auto mid = prop.interpolate(5);
  ASSERT_TRUE(mid.has_value());
  EXPECT_DOUBLE_EQ(mid->gyro.z(), 2.0);
  EXPECT_DOUBLE_EQ(mid->accel.x(), 2.0);
  EXPECT_FALSE(prop.interpolate(11).has_value());
  ImuState x;
  EXPECT_FALSE(prop.propagate(x, 11).has_value());
  EXPECT_TRUE(prop.propagate(x, 10).has_value());
  prop.feed(ImuSample{20, Vec3::Zero(), Vec3::Zero()});
  prop.discard_before(15);
  EXPECT_EQ(prop.buffer().front().t, 10);
}

// Constant rate about a fixed axis: the orientation is exactly Exp(ω t).
TEST(Propagator, ConstantRotationIsExact) {
  Propagator prop(ImuNoise{}, 9.81);
  const Vec3 w(0.4, -1.1, 0.7);
  for (int i = 0; i <= 100; ++i) prop.feed(ImuSample{seconds_to_ns(0.01 * i), w, Vec3(0, 0, 9.81)});
  ImuState x;
  const auto r = prop.predict(x, seconds_to_ns(1.0));
  ASSERT_TRUE(r.has_value());
  EXPECT_LT((r->R_ItoG() - exp_so3(w)).norm(), 1e-9);
}

}  // namespace
}  // namespace pgdvio
