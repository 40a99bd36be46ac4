#pragma once
// The ground-truth motion: a C² curve for the camera frame {C} in {G} with analytic velocity,
// acceleration, angular velocity and angular acceleration, from which the IMU readings follow
// exactly. Two orientation parametrisations share one interface:
//  - Euler (scene trajectories): yaw/pitch/roll splines of a body {B} (x forward, y left, z up)
//    that carries the camera looking along x, R_CtoG = Rz(yaw) Ry(pitch) Rx(roll) R_CtoB;
//  - quaternion (fits to recorded trajectories): a B-spline on the quaternion's 4 components,
//    normalised, which represents any orientation without singularities.
// Time is seconds on the IMU clock relative to the trajectory's origin t0 (a Timestamp).
#include <Eigen/Core>
#include <random>
#include <vector>

#include "pgdvio/core/time.hpp"
#include "pgdvio/sim/bspline.hpp"
#include "pgdvio/sim/scene.hpp"

namespace pgdvio::sim {

/// Pose of {C} in {G} and its derivatives at one instant.
struct CameraMotion {
  Eigen::Matrix3d R_CtoG = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_CinG = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_CinG = Eigen::Vector3d::Zero();  ///< m/s
  Eigen::Vector3d a_CinG = Eigen::Vector3d::Zero();  ///< m/s²
  Eigen::Vector3d w_C = Eigen::Vector3d::Zero();      ///< angular velocity in {C}, rad/s
  Eigen::Vector3d alpha_C = Eigen::Vector3d::Zero();  ///< angular acceleration in {C}, rad/s²
};

/// The IMU's true state and its exact (noise- and bias-free) readings at one instant.
struct ImuKinematics {
  Eigen::Matrix3d R_ItoG = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_IinG = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_IinG = Eigen::Vector3d::Zero();  ///< m/s
  Eigen::Vector3d a_IinG = Eigen::Vector3d::Zero();  ///< m/s²
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();    ///< angular velocity in {I}, rad/s
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();   ///< specific force R_GtoI (a - g) in {I}, m/s²
};

class Trajectory {
 public:
  Trajectory() = default;

  /// Euler-parametrised trajectory: position and yaw/pitch/roll splines of {B}.
  static Trajectory from_euler(UniformBSpline<3> p_BinG, UniformBSpline<3> ypr, Timestamp t0);
  /// Quaternion-parametrised trajectory: position of {C} and a spline on q_CtoG (x y z w).
  static Trajectory from_quaternion(UniformBSpline<3> p_CinG, UniformBSpline<4> q_CtoG, Timestamp t0);

  Timestamp t0() const { return t0_; }
  double duration() const { return pos_.t_end(); }
  Timestamp t_end() const { return t0_ + seconds_to_ns(duration()); }

  /// Camera motion at time t (s since t0); constant outside [0, duration()].
  CameraMotion camera(double t) const;
  CameraMotion camera_at(Timestamp t) const { return camera(ns_to_seconds(t - t0_)); }

  /// IMU state and exact readings, given the extrinsics {I}->{C} and gravity magnitude
  /// (gravity is −g along z of {G}).
  ImuKinematics imu(double t, const Eigen::Matrix3d& R_ItoC, const Eigen::Vector3d& p_IinC,
                    double gravity) const;
  ImuKinematics imu_at(Timestamp t, const Eigen::Matrix3d& R_ItoC, const Eigen::Vector3d& p_IinC,
                       double gravity) const {
    return imu(ns_to_seconds(t - t0_), R_ItoC, p_IinC, gravity);
  }

  /// Length of the camera's path, m (numerically integrated).
  double path_length() const { return path_length_between(0.0, duration()); }
  /// Length of the path travelled between two clock times (clipped to the curve), m.
  double path_length(Timestamp from, Timestamp to) const {
    return path_length_between(ns_to_seconds(from - t0_), ns_to_seconds(to - t0_));
  }

 private:
  double path_length_between(double a, double b) const;
  bool quaternion_ = false;
  UniformBSpline<3> pos_;
  UniformBSpline<3> ypr_;
  UniformBSpline<4> quat_;
  Timestamp t0_ = 0;
};

/// Fixed rotation of the camera on the body {B}: optical axis along x, image x right (−y), y down (−z).
Eigen::Matrix3d R_CtoB();

/// Builds the scene's trajectory: waypoints (looped) joined by rounded turns, a speed profile
/// that respects max_accel and max_yaw_rate, rest at start and end, and the motion style of the
/// kind (wheeled: planar with small vibration; handheld: walking bob and sway). Positions are in
/// the scene's frame minus `origin_shift` (so {G} = scene frame − shift). Random parts draw
/// from `rng`.
Trajectory make_scene_trajectory(const Scene& scene, const Eigen::Vector3d& origin_shift,
                                 Timestamp t0, std::mt19937_64& rng);

/// The camera's start position in the scene frame (the shift that defines {G}).
Eigen::Vector3d scene_start_position(const Scene& scene);

}  // namespace pgdvio::sim
