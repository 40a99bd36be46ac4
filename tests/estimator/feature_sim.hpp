#pragma once
// A minimal feature-level visual-inertial simulation for filter-consistency tests: a smooth
// trajectory with analytic acceleration, IMU readings with white noise and bias random walk at the
// densities of ImuNoise, and pixel observations of random 3D points with Gaussian pixel noise.
#include <cmath>
#include <random>
#include <vector>

#include "pgdvio/core/camera.hpp"
#include "pgdvio/core/sensor_data.hpp"
#include "pgdvio/core/so3.hpp"
#include "pgdvio/imu/imu_state.hpp"

namespace pgdvio::testing {

struct SimPose {
  Mat3 R_ItoG;
  Vec3 p, v, a;  // position, velocity, acceleration of {I} in {G}
};

/// Circle of radius 3 m at 0.3 rad/s with a vertical wave; the body yaws along the path, looking
/// partly outwards, and rolls and pitches gently.
inline SimPose sim_pose(double t) {
  const double r = 3.0, w = 0.3, h = 0.3;
  SimPose s;
  s.p = Vec3(r * std::cos(w * t), r * std::sin(w * t), h * std::sin(2 * w * t));
  s.v = Vec3(-r * w * std::sin(w * t), r * w * std::cos(w * t), 2 * h * w * std::cos(2 * w * t));
  s.a = Vec3(-r * w * w * std::cos(w * t), -r * w * w * std::sin(w * t),
             -4 * h * w * w * std::sin(2 * w * t));
  const double yaw = w * t + M_PI / 2 - 0.6, pitch = 0.1 * std::sin(0.7 * t),
               roll = 0.1 * std::sin(1.3 * t);
  s.R_ItoG = exp_so3(Vec3(0, 0, yaw)) * exp_so3(Vec3(0, pitch, 0)) * exp_so3(Vec3(roll, 0, 0));
  return s;
}

/// Body angular rate at t (central difference of the analytic orientation, error ~1e-9 rad/s).
inline Vec3 sim_omega(double t) {
  const double h = 1e-5;
  return log_so3(sim_pose(t - h).R_ItoG.transpose() * sim_pose(t + h).R_ItoG) / (2 * h);
}

struct FeatureSim {
  double duration = 15.0;     // s
  double imu_rate = 200.0;    // Hz
  double cam_rate = 10.0;     // Hz
  double pixel_sigma = 1.0;   // px
  double gravity = 9.81;      // m/s²
  int num_points = 400;
  ImuNoise noise;
  SensorCalibration calib;
  std::vector<Vec3> points;           // landmarks in {G}
  std::vector<ImuSample> imu;         // noisy readings
  std::vector<Timestamp> frame_times; // camera times (no time offset)
  std::vector<Vec3> bg_true, ba_true; // true biases at each IMU sample

  explicit FeatureSim(unsigned seed) {
    calib.camera.fx = calib.camera.fy = 400.0;
    calib.camera.cx = 320.0;
    calib.camera.cy = 240.0;
    // Camera looks along the body x-axis: z_C = x_I, x_C = −y_I, y_C = −z_I.
    Mat3 R_CtoI;
    R_CtoI << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    calib.R_ItoC = R_CtoI.transpose();
    calib.p_IinC = Vec3(0.02, -0.01, 0.05);
    calib.imu = noise;
    calib.gravity = gravity;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> ang(0, 2 * M_PI), z(-2.0, 3.0), rad(6.0, 8.0);
    for (int i = 0; i < num_points; ++i) {
      const double a = ang(rng), rr = rad(rng);
      points.emplace_back(rr * std::cos(a), rr * std::sin(a), z(rng));
    }
    make_imu(rng);
    const int frames = static_cast<int>(duration * cam_rate);
    for (int k = 1; k < frames; ++k) frame_times.push_back(seconds_to_ns(k / cam_rate));
  }

  void make_imu(std::mt19937& rng) {
    std::normal_distribution<double> n01(0.0, 1.0);
    auto randn = [&] { return Vec3(n01(rng), n01(rng), n01(rng)); };
    const double dt = 1.0 / imu_rate;
    Vec3 bg(0.004, -0.003, 0.002), ba(0.05, -0.04, 0.03);
    const int n = static_cast<int>(duration * imu_rate) + 1;
    for (int i = 0; i < n; ++i) {
      const double t = i * dt;
      const SimPose s = sim_pose(t);
      ImuSample m;
      m.t = seconds_to_ns(t);
      m.gyro = sim_omega(t) + bg + noise.gyro_noise / std::sqrt(dt) * randn();
      m.accel = s.R_ItoG.transpose() * (s.a + Vec3(0, 0, gravity)) + ba +
                noise.accel_noise / std::sqrt(dt) * randn();
      imu.push_back(m);
      bg_true.push_back(bg);
      ba_true.push_back(ba);
      bg += noise.gyro_walk * std::sqrt(dt) * randn();
      ba += noise.accel_walk * std::sqrt(dt) * randn();
    }
  }

  /// The true IMU state at a time on the IMU grid or between (biases of the nearest sample).
  ImuState truth(Timestamp t) const {
    const SimPose s = sim_pose(ns_to_seconds(t));
    ImuState x;
    x.t = t;
    x.R_GtoI = s.R_ItoG.transpose();
    x.p_IinG = s.p;
    x.v_IinG = s.v;
    const size_t i = std::min(imu.size() - 1,
                              static_cast<size_t>(std::llround(ns_to_seconds(t) * imu_rate)));
    x.bg = bg_true[i];
    x.ba = ba_true[i];
    return x;
  }

  struct Obs {
    int id;
    Vec2 pixel;
  };
  /// Noisy observations of the points visible at time t.
  std::vector<Obs> observe(Timestamp t, std::mt19937& rng) const {
    std::normal_distribution<double> n01(0.0, 1.0);
    const ImuState x = truth(t);
    std::vector<Obs> out;
    for (int i = 0; i < static_cast<int>(points.size()); ++i) {
      const Vec3 p_FinC = calib.R_ItoC * (x.R_GtoI * (points[i] - x.p_IinG)) + calib.p_IinC;
      if (p_FinC.z() < 0.5 || p_FinC.z() > 12.0) continue;
      const auto px = calib.camera.project(p_FinC);
      if (!px || !calib.camera.in_image(*px, 5.0)) continue;
      out.push_back({i, *px + pixel_sigma * Vec2(n01(rng), n01(rng))});
    }
    return out;
  }
};

}  // namespace pgdvio::testing
