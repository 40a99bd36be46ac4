#pragma once
// Static initialization (the wheeled-robot case): while the platform stands still the gyroscope
// reads its bias and the accelerometer reads gravity, R_GtoI (0, 0, g) = mean specific force.
// Handles: a sequence that starts with at least `window` seconds without motion. Does not handle:
// a sequence that starts moving (the estimator's dynamic initializer covers that), yaw (it is
// unobservable; set to zero) or the accelerometer bias (not separable from tilt; starts at zero).
#include <optional>
#include <string>

#include "pgdvio/core/sensor_data.hpp"
#include "pgdvio/imu/imu_state.hpp"
#include "pgdvio/imu/propagator.hpp"

namespace pgdvio {

struct StaticInitOptions {
  double window = 0.5;               ///< still interval used, s
  double max_accel_std = 0.15;       ///< largest accelerometer std over the window to call it still, m/s²
  double max_gyro_std = 0.05;        ///< largest gyroscope std over the window, rad/s
  double sigma_tilt = 0.02;          ///< prior std of roll/pitch, rad
  double sigma_yaw = 1e-4;           ///< prior std of yaw (gauge, fixed at 0), rad
  double sigma_position = 1e-4;      ///< prior std of the position (gauge), m
  double sigma_velocity = 0.02;      ///< prior std of the velocity, m/s
  double sigma_accel_bias = 0.1;     ///< prior std of the accelerometer bias, m/s²
  double min_sigma_gyro_bias = 1e-3; ///< floor of the gyroscope bias prior std, rad/s

  template <class V>
  void visit(V& v) {
    v("window", window, "still interval used, s");
    v("max_accel_std", max_accel_std, "max accelerometer std to call the window still, m/s^2");
    v("max_gyro_std", max_gyro_std, "max gyroscope std to call the window still, rad/s");
    v("sigma_tilt", sigma_tilt, "prior std of roll/pitch, rad");
    v("sigma_yaw", sigma_yaw, "prior std of yaw, rad");
    v("sigma_position", sigma_position, "prior std of position, m");
    v("sigma_velocity", sigma_velocity, "prior std of velocity, m/s");
    v("sigma_accel_bias", sigma_accel_bias, "prior std of accelerometer bias, m/s^2");
    v("min_sigma_gyro_bias", min_sigma_gyro_bias, "floor of the gyro bias prior std, rad/s");
  }
};

/// An initial IMU state with its prior covariance (error order of ImuState).
struct ImuInit {
  ImuState x;
  Mat15 P = Mat15::Zero();
  /// The moving start's gyroscope-bias standard error per axis, from its intervals' scatter, rad/s
  /// (zero for the static start, whose bias is the mean of the still gyroscope).
  Vec3 bg_standard_error = Vec3::Zero();
};

/// Result of one attempt: a state, or why not yet (a one-line, human-readable reason).
struct InitAttempt {
  std::optional<ImuInit> init;
  std::string reason;  ///< empty on success
  bool moving = false; ///< the window was not still (a dynamic start is needed)
};

/// Tries to initialize at IMU time `t` from the readings in [t − window, t] of `buffer`.
InitAttempt try_static_init(const std::deque<ImuSample>& buffer, Timestamp t, double gravity,
                            const ImuNoise& noise, const StaticInitOptions& options);

/// Orientation R_GtoI whose {I} z-axis reading of gravity is `specific_force` (yaw = 0).
Mat3 gravity_aligned_rotation(const Vec3& specific_force);

}  // namespace pgdvio
