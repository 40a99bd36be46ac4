#pragma once
// Initialization for sequences that start in motion (handheld), using depth for the scale.
//
// Over a short window of frames: features with valid depth in consecutive frames give 3D-3D
// matches, so the camera motion between frames follows metrically by a closed-form rigid
// alignment (no scale ambiguity, unlike monocular VIO). With those poses fixed, the IMU position
// constraint over the window
//   p_k = p_0 + v_0 t_k + ½ g t_k² + ∫∫ R_ItoW(t) a_m(t) dt²      (everything in the first camera's frame)
// is linear in the initial velocity v_0 and the gravity vector g; gravity's direction then gives
// roll and pitch. The gyroscope bias is the mean difference between the gyroscope and the
// visual rotation rate.
//
// Handles: a moving start with enough textured surfaces within depth range (at least
// `min_matches` depth matches between consecutive frames) and some change of acceleration over the
// window. Refuses (with the reason, and the estimator retries on the next frame): too few frames,
// too few depth matches, a gravity estimate whose magnitude is off by more than `max_gravity_error`.
#include <deque>
#include <optional>
#include <string>

#include "pgdvio/core/sensor_data.hpp"
#include "pgdvio/imu/static_initializer.hpp"
#include "pgdvio/points/point_tracker.hpp"

namespace pgdvio {

struct DynamicInitOptions {
  /// Frames in the window, count. On TUM fr1/rpy (hand-held, turning at a median 80 deg/s) 10
  /// frames (0.33 s) left the start ~8 deg off in tilt, which the first visual updates then
  /// corrected in jumps of several degrees; 20 frames: points-mode ATE 0.039 -> 0.025 m over the
  /// 5 s, rotation 2.9 -> 1.5 deg (3 IMU seeds). Simulated scenes start still (static start).
  int frames = 20;
  int min_matches = 15;              ///< depth matches needed between consecutive frames, count
  double max_match_residual = 0.05;  ///< alignment residual beyond which a match is an outlier, m
  double max_gravity_error = 0.3;    ///< allowed | |g| − gravity |, m/s²
  double sigma_tilt = 0.05;          ///< prior std of roll/pitch, rad
  double sigma_velocity = 0.1;       ///< prior std of the velocity, m/s
  /// Prior std of the gyroscope bias, rad/s. The window's bias estimate is fused with N(0, σ²) by
  /// its standard error, but the filter starts with σ itself, not the smaller fused std: the
  /// intervals' errors are correlated (chained alignments, rolling shutter), so their scatter
  /// understates the error. On the real fixture (IMU seeds 5-7, IMU pose and clock) the fusion
  /// took the rotation error from 1.03 / 1.11 / 1.02 deg to 0.94 / 1.09 / 0.98; starting with the
  /// fused std as well gave 0.93 / 1.07 / 0.97 but left planes behind points (0.0156 against 0.0154 m).
  double sigma_gyro_bias = 0.01;

  template <class V>
  void visit(V& v) {
    v("frames", frames, "frames in the window, count");
    v("min_matches", min_matches, "depth matches needed between consecutive frames, count");
    v("max_match_residual", max_match_residual, "alignment residual of an outlier match, m");
    v("max_gravity_error", max_gravity_error, "allowed error of the gravity magnitude, m/s^2");
    v("sigma_tilt", sigma_tilt, "prior std of roll/pitch, rad");
    v("sigma_velocity", sigma_velocity, "prior std of the velocity, m/s");
    v("sigma_gyro_bias", sigma_gyro_bias, "prior std of the gyroscope bias, rad/s");
  }
};

/// Tries to initialize at the last frame of `frames` (observations in time order, camera clock).
/// `imu` must cover the window on the IMU clock (t_imu = t_cam + time offset).
InitAttempt try_dynamic_init(const std::deque<FrameObservations>& frames,
                             const std::deque<ImuSample>& imu, const SensorCalibration& calib,
                             const StaticInitOptions& static_options,
                             const DynamicInitOptions& options);

/// Rigid alignment a ≈ R b + t of matched 3D points with iterative outlier rejection (Kabsch).
/// nullopt with fewer than `min_matches` inliers.
struct RigidFit {
  Mat3 R;
  Vec3 t;
  int inliers = 0;
};
std::optional<RigidFit> align_points(const std::vector<Vec3>& a, const std::vector<Vec3>& b,
                                     int min_matches, double max_residual);

}  // namespace pgdvio
