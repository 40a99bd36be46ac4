// Moving-start initializer: from depth matches and the IMU over ten frames of the circle
// trajectory (noisy IMU, 1 px, exact depth) it recovers gravity's direction, the velocity and the
// gyroscope bias; it says why when it cannot start.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "feature_sim.hpp"
#include "pgdvio/estimator/dynamic_initializer.hpp"

namespace pgdvio {
namespace {

/// The window these tests simulate: ten frames (the default window is longer).
DynamicInitOptions ten_frames() {
  DynamicInitOptions o;
  o.frames = 10;
  return o;
}

std::deque<FrameObservations> frames_from(const testing::FeatureSim& sim, double t0, int n,
                                          double depth_sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::deque<FrameObservations> out;
  for (int k = 0; k < n; ++k) {
    const Timestamp t = seconds_to_ns(t0 + 0.1 * k);
    FrameObservations f;
    f.t = t;
    const ImuState x = sim.truth(t);
    for (const auto& o : sim.observe(t, rng)) {
      const Vec3 p_C = sim.calib.R_ItoC * (x.R_GtoI * (sim.points[o.id] - x.p_IinG)) + sim.calib.p_IinC;
      PointObservation po;
      po.id = static_cast<FeatureId>(o.id);
      po.pixel = o.pixel;
      po.uv_norm = sim.calib.camera.undistort(o.pixel);
      po.depth = p_C.z() * (1.0 + depth_sigma * n01(rng));
      f.points.push_back(po);
    }
    out.push_back(f);
  }
  return out;
}

TEST(DynamicInitializer, RecoversGravityVelocityAndGyroBias) {
  const testing::FeatureSim sim(3);
  const std::deque<ImuSample> imu(sim.imu.begin(), sim.imu.end());
  const auto frames = frames_from(sim, 2.0, 10, 0.002, 5);
  const InitAttempt a = try_dynamic_init(frames, imu, sim.calib, StaticInitOptions{}, ten_frames());
  ASSERT_TRUE(a.init.has_value()) << a.reason;
  const ImuState truth = sim.truth(frames.back().t);
  // Yaw is free: compare gravity's direction and the velocity, both seen in {I}.
  const double tilt_err = std::acos(std::min(1.0, a.init->x.R_GtoI.col(2).dot(truth.R_GtoI.col(2))));
  EXPECT_LT(tilt_err, 0.01) << "tilt error " << tilt_err << " rad";
  const Vec3 v_est_I = a.init->x.R_GtoI * a.init->x.v_IinG, v_true_I = truth.R_GtoI * truth.v_IinG;
  EXPECT_LT((v_est_I - v_true_I).norm(), 0.05) << v_est_I.transpose() << " vs " << v_true_I.transpose();
  // Each of the 9 frame-to-frame rotations is good to ~3e-4 rad here (1 px and 0.2 % depth on
  // points 3-11 m away), so over 0.9 s the bias is good to ~1.2e-3 rad/s (1σ): well inside the
  // prior std (DynamicInitOptions::sigma_gyro_bias = 0.01) the filter starts with.
  EXPECT_LT((a.init->x.bg - truth.bg).norm(), 4e-3);
  EXPECT_EQ(a.init->x.t, frames.back().t + sim.calib.time_offset);
}

// The window's bias is fused with the zero-mean prior by its standard error: on good depth the
// mean stands; on noisy depth, where the intervals scatter by more than the prior's std, the
// fused estimate is closer to the truth than the mean it came from.
TEST(DynamicInitializer, FusesANoisyGyroBiasWithThePrior) {
  const testing::FeatureSim sim(3);
  const std::deque<ImuSample> imu(sim.imu.begin(), sim.imu.end());
  const DynamicInitOptions opt = ten_frames();
  // The window's plain mean, from the initializer itself: under a prior this wide the fusion
  // leaves the mean as it is.
  DynamicInitOptions flat = opt;
  flat.sigma_gyro_bias = 1e3;
  const auto good_frames = frames_from(sim, 2.0, 10, 0.002, 5);
  const InitAttempt good = try_dynamic_init(good_frames, imu, sim.calib, StaticInitOptions{}, opt);
  const InitAttempt good_mean = try_dynamic_init(good_frames, imu, sim.calib, StaticInitOptions{}, flat);
  ASSERT_TRUE(good.init.has_value()) << good.reason;
  ASSERT_TRUE(good_mean.init.has_value()) << good_mean.reason;
  EXPECT_LT(good.init->bg_standard_error.maxCoeff(), 0.5 * opt.sigma_gyro_bias);
  for (int a = 0; a < 3; ++a) {
    EXPECT_GE(std::abs(good.init->x.bg[a]), 0.8 * std::abs(good_mean.init->x.bg[a])) << a;
    EXPECT_LE(std::abs(good.init->x.bg[a]), std::abs(good_mean.init->x.bg[a])) << a;
  }
  double err_fused = 0.0, err_mean = 0.0, se_max = 0.0;
  int n = 0;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const auto frames = frames_from(sim, 2.0, 10, 0.01, seed);  // 1 % depth
    const InitAttempt a = try_dynamic_init(frames, imu, sim.calib, StaticInitOptions{}, opt);
    const InitAttempt plain = try_dynamic_init(frames, imu, sim.calib, StaticInitOptions{}, flat);
    if (!a.init || !plain.init) continue;  // a few windows fail the gravity check at this noise
    const Vec3 truth = sim.truth(frames.back().t).bg;
    err_fused += (a.init->x.bg - truth).squaredNorm();
    err_mean += (plain.init->x.bg - truth).squaredNorm();
    se_max = std::max(se_max, a.init->bg_standard_error.maxCoeff());
    ++n;
  }
  ASSERT_GE(n, 8);
  std::printf("1 %% depth, %d windows: bias RMS error fused %.4f rad/s, mean %.4f; largest standard error %.4f\n",
              n, std::sqrt(err_fused / n), std::sqrt(err_mean / n), se_max);
  EXPECT_GT(se_max, opt.sigma_gyro_bias) << "the noisy windows should scatter beyond the prior";
  EXPECT_LT(std::sqrt(err_fused / n), 0.7 * std::sqrt(err_mean / n))
      << "fused " << std::sqrt(err_fused / n) << " rad/s against the mean's " << std::sqrt(err_mean / n);
}

TEST(DynamicInitializer, SaysWhyItCannotStart) {
  const testing::FeatureSim sim(4);
  const std::deque<ImuSample> imu(sim.imu.begin(), sim.imu.end());
  auto frames = frames_from(sim, 2.0, 4, 0.0, 6);
  InitAttempt a = try_dynamic_init(frames, imu, sim.calib, StaticInitOptions{}, ten_frames());
  EXPECT_FALSE(a.init.has_value());
  EXPECT_NE(a.reason.find("collecting frames"), std::string::npos) << a.reason;
  frames = frames_from(sim, 2.0, 10, 0.0, 6);
  for (auto& f : frames)
    for (auto& p : f.points) p.depth = 0.0;  // no depth anywhere
  a = try_dynamic_init(frames, imu, sim.calib, StaticInitOptions{}, ten_frames());
  EXPECT_FALSE(a.init.has_value());
  EXPECT_NE(a.reason.find("depth matches"), std::string::npos) << a.reason;
}

TEST(DynamicInitializer, AlignPointsIsExactAndRejectsOutliers) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-2, 2);
  const Mat3 R = exp_so3(Vec3(0.1, -0.3, 0.2));
  const Vec3 t(0.3, -0.1, 0.05);
  std::vector<Vec3> a, b;
  for (int i = 0; i < 40; ++i) {
    const Vec3 p(u(rng), u(rng), 3 + u(rng));
    b.push_back(p);
    a.push_back(R * p + t + (i % 10 == 0 ? Vec3(0.5, 0, 0) : Vec3::Zero()));
  }
  const auto fit = align_points(a, b, 15, 0.05);
  ASSERT_TRUE(fit.has_value());
  EXPECT_EQ(fit->inliers, 36);
  EXPECT_LT((fit->R - R).norm(), 1e-12);
  EXPECT_LT((fit->t - t).norm(), 1e-12);
}

}  // namespace
}  // namespace pgdvio
