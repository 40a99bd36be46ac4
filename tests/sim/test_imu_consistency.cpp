// The IMU readings are exact derivatives of the ground truth: integrating them from the true
// initial state must reproduce the trajectory.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "pgdvio/core/so3.hpp"
#include "pgdvio/sim/simulation.hpp"
#include "test_scenes.hpp"

namespace pgdvio::sim {
namespace {

struct State {
  Eigen::Quaterniond q;  // R_ItoG
  Eigen::Vector3d p, v;
};
struct Deriv {
  Eigen::Vector4d dq;
  Eigen::Vector3d dp, dv;
};

Deriv f(const State& s, const Eigen::Vector3d& w, const Eigen::Vector3d& a, double g) {
  const Eigen::Quaterniond omega(0.0, w.x(), w.y(), w.z());
  const Eigen::Quaterniond qd = s.q * omega;
  Deriv d;
  d.dq = 0.5 * qd.coeffs();
  d.dp = s.v;
  d.dv = s.q.toRotationMatrix() * a + Eigen::Vector3d(0, 0, -g);
  return d;
}

State add(const State& s, const Deriv& d, double h) {
  State r;
  r.q.coeffs() = s.q.coeffs() + h * d.dq;
  r.q.normalize();
  r.p = s.p + h * d.dp;
  r.v = s.v + h * d.dv;
  return r;
}

/// RK4 from t_a over `seconds` with readings given by `reading(t, w, a)`.
template <class Reading>
State integrate(State s, double t_a, double seconds, double h, double g, Reading reading) {
  const int steps = static_cast<int>(std::lround(seconds / h));
  for (int i = 0; i < steps; ++i) {
    const double t = t_a + i * h;
    Eigen::Vector3d w0, a0, w1, a1, w2, a2;
    reading(t, w0, a0);
    reading(t + 0.5 * h, w1, a1);
    reading(t + h, w2, a2);
    const Deriv k1 = f(s, w0, a0, g);
    const Deriv k2 = f(add(s, k1, 0.5 * h), w1, a1, g);
    const Deriv k3 = f(add(s, k2, 0.5 * h), w1, a1, g);
    const Deriv k4 = f(add(s, k3, h), w2, a2, g);
    Deriv sum{k1.dq + 2 * k2.dq + 2 * k3.dq + k4.dq, k1.dp + 2 * k2.dp + 2 * k3.dp + k4.dp,
              k1.dv + 2 * k2.dv + 2 * k3.dv + k4.dv};
    s = add(s, sum, h / 6.0);
  }
  return s;
}

Scene noiseless(const std::string& kind) {
  Scene s = parse_scene(testing::room_yaml(kind, "sensors: {imu: {noise: false, rate_hz: 1000}}\n"), "room.yaml");
  return s;
}

void check_exact_readings(const std::string& kind) {
  const Simulation sim(noiseless(kind));
  const Trajectory& tr = sim.trajectory();
  const SensorCalibration& c = sim.true_calibration();
  const double t_a = 0.5, T = 10.0;
  const ImuKinematics k0 = tr.imu(t_a, c.R_ItoC, c.p_IinC, c.gravity);
  State s{Eigen::Quaterniond(k0.R_ItoG), k0.p_IinG, k0.v_IinG};
  s = integrate(s, t_a, T, 1e-3, c.gravity, [&](double t, Eigen::Vector3d& w, Eigen::Vector3d& a) {
    const ImuKinematics k = tr.imu(t, c.R_ItoC, c.p_IinC, c.gravity);
    w = k.gyro;
    a = k.accel;
  });
  const ImuKinematics k1 = tr.imu(t_a + T, c.R_ItoC, c.p_IinC, c.gravity);
  EXPECT_GT((k1.p_IinG - k0.p_IinG).norm(), 3.0) << "the window must contain real motion";
  EXPECT_LT((s.p - k1.p_IinG).norm(), 1e-3);
  EXPECT_LT((s.v - k1.v_IinG).norm(), 1e-3);
  EXPECT_LT(log_so3(s.q.toRotationMatrix().transpose() * k1.R_ItoG).norm(), 1e-5);
}

TEST(ImuConsistency, WheeledExactReadingsReproduceTruth) { check_exact_readings("wheeled"); }
TEST(ImuConsistency, HandheldExactReadingsReproduceTruth) { check_exact_readings("handheld"); }

TEST(ImuConsistency, NoiselessSamplesReproduceTruth) {
  // The 1 kHz noiseless samples, linearly interpolated inside RK4, over 10 s.
  const Simulation sim(noiseless("wheeled"));
  const auto& imu = sim.imu();
  const auto& gt = sim.imu_states();
  const double dt = 1e-3;
  const std::size_t i0 = 500, n = 10000;
  ASSERT_GT(imu.size(), i0 + n);
  EXPECT_TRUE(gt[i0].bg.isZero() && gt[i0].ba.isZero());
  State s{Eigen::Quaterniond(gt[i0].R_ItoG), gt[i0].p_IinG, gt[i0].v_IinG};
  const double t_a = ns_to_seconds(imu[i0].t);
  s = integrate(s, t_a, n * dt, dt, sim.true_calibration().gravity,
                [&](double t, Eigen::Vector3d& w, Eigen::Vector3d& a) {
                  const double x = (t - t_a) / dt;
                  const std::size_t j = std::min(i0 + static_cast<std::size_t>(x), imu.size() - 2);
                  const double u = t - ns_to_seconds(imu[j].t);
                  w = imu[j].gyro + (imu[j + 1].gyro - imu[j].gyro) * (u / dt);
                  a = imu[j].accel + (imu[j + 1].accel - imu[j].accel) * (u / dt);
                });
  EXPECT_LT((s.p - gt[i0 + n].p_IinG).norm(), 1e-3);
  EXPECT_LT(log_so3(s.q.toRotationMatrix().transpose() * gt[i0 + n].R_ItoG).norm(), 1e-4);
}

TEST(ImuConsistency, StillAtStartAndGravityReading) {
  const Simulation sim(noiseless("wheeled"));
  const auto& s = sim.imu()[100];  // 0.1 s: inside start_still
  EXPECT_LT(s.gyro.norm(), 1e-12);
  EXPECT_NEAR(s.accel.norm(), 9.81, 1e-9);
  const Eigen::Vector3d up_in_I = sim.imu_states()[100].R_ItoG.transpose() * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(s.accel.dot(up_in_I), 9.81, 1e-9);  // specific force points up
}

TEST(ImuConsistency, NoisyReadingsHaveTheConfiguredDensities) {
  Scene sc = parse_scene(testing::room_yaml(), "room.yaml");
  const Simulation sim(sc);
  const auto& imu = sim.imu();
  const auto& gt = sim.imu_states();
  const SensorCalibration& c = sim.true_calibration();
  double sg = 0.0;
  const std::size_t n = 150;  // still period
  for (std::size_t i = 0; i < n; ++i) {
    const ImuKinematics k = sim.trajectory().imu_at(imu[i].t, c.R_ItoC, c.p_IinC, c.gravity);
    sg += (imu[i].gyro - k.gyro - gt[i].bg).squaredNorm();
  }
  const double sigma = std::sqrt(sg / (3.0 * n));
  const double expected = c.imu.gyro_noise * std::sqrt(c.imu.rate_hz);
  EXPECT_NEAR(sigma, expected, 0.2 * expected);
}

}  // namespace
}  // namespace pgdvio::sim
