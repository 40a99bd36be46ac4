#include "pgdvio/imu/static_initializer.hpp"

#include <cmath>
#include <cstdio>

namespace pgdvio {

Mat3 gravity_aligned_rotation(const Vec3& specific_force) {
  // At rest the accelerometer measures R_GtoI (0, 0, g): the {G} z-axis in {I} is f / |f|.
  const Vec3 z_inI = specific_force.normalized();
  // Any x orthogonal to it; take the {I} x-axis projected, which keeps yaw continuous.
  Vec3 x_inI = Vec3::UnitX() - z_inI * z_inI.x();
  if (x_inI.norm() < 1e-6) x_inI = Vec3::UnitY() - z_inI * z_inI.y();
  x_inI.normalize();
  const Vec3 y_inI = z_inI.cross(x_inI);
  Mat3 R_GtoI;  // columns: the {G} axes expressed in {I}
  R_GtoI.col(0) = x_inI;
  R_GtoI.col(1) = y_inI;
  R_GtoI.col(2) = z_inI;
  return R_GtoI;
}

InitAttempt try_static_init(const std::deque<ImuSample>& buffer, Timestamp t, double gravity,
                            const ImuNoise& noise, const StaticInitOptions& options) {
  InitAttempt out;
  const Timestamp t0 = t - seconds_to_ns(options.window);
  if (buffer.empty() || buffer.front().t > t0) {
    out.reason = "waiting for " + std::to_string(options.window) + " s of IMU data";
    return out;
  }
  Vec3 sum_a = Vec3::Zero(), sum_w = Vec3::Zero(), sq_a = Vec3::Zero(), sq_w = Vec3::Zero();
  int n = 0;
  for (const ImuSample& s : buffer) {
    if (s.t < t0 || s.t > t) continue;
    sum_a += s.accel;
    sum_w += s.gyro;
    sq_a += s.accel.cwiseAbs2();
    sq_w += s.gyro.cwiseAbs2();
    ++n;
  }
  if (n < 10) {
    out.reason = "too few IMU readings in the initialization window";
    return out;
  }
  const Vec3 mean_a = sum_a / n, mean_w = sum_w / n;
  const double std_a = std::sqrt(std::max(0.0, (sq_a / n - mean_a.cwiseAbs2()).sum()));
  const double std_w = std::sqrt(std::max(0.0, (sq_w / n - mean_w.cwiseAbs2()).sum()));
  if (std_a > options.max_accel_std || std_w > options.max_gyro_std) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "not still (accel std %.3f m/s^2 > %.3f or gyro std %.3f rad/s > %.3f)", std_a,
                  options.max_accel_std, std_w, options.max_gyro_std);
    out.reason = buf;
    out.moving = true;
    return out;
  }
  if (std::abs(mean_a.norm() - gravity) > 0.05 * gravity) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "still, but the specific force %.3f m/s^2 is not gravity %.3f",
                  mean_a.norm(), gravity);
    out.reason = buf;
    return out;
  }
  ImuInit init;
  init.x.t = t;
  init.x.R_GtoI = gravity_aligned_rotation(mean_a);
  init.x.bg = mean_w;
  // Prior: tilt from the averaging, yaw and position are the gauge, bias std from the averaging.
  const double dur = ns_to_seconds(t - t0);
  const double sbg = std::max(options.min_sigma_gyro_bias, noise.gyro_noise / std::sqrt(dur));
  Vec15 sig;
  sig << options.sigma_tilt, options.sigma_tilt, options.sigma_yaw, Vec3::Constant(options.sigma_position),
      Vec3::Constant(options.sigma_velocity), Vec3::Constant(sbg), Vec3::Constant(options.sigma_accel_bias);
  // The tilt/yaw split holds in {G}; the error is in {I}: rotate the orientation block.
  Mat15 P = sig.cwiseAbs2().asDiagonal();
  const Mat3 R = init.x.R_GtoI;
  P.block<3, 3>(0, 0) = R * P.block<3, 3>(0, 0) * R.transpose();
  init.P = P;
  out.init = init;
  return out;
}

}  // namespace pgdvio
