#pragma once
// Measurements as every dataset source delivers them, and the sensor calibration.
#include <Eigen/Core>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <string>

#include "pgdvio/core/camera.hpp"
#include "pgdvio/core/time.hpp"

namespace pgdvio {

/// One IMU reading on the IMU clock: angular rate (rad/s) and specific force (m/s²) in {I}.
struct ImuSample {
  Timestamp t = 0;
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();
};

/// What was computed ahead from a frame's images alone (pgdvio/estimator/frame_preparer.hpp).
struct PreparedFrame;

/// One registered RGB-D frame on the camera clock.
struct RgbdFrame {
  Timestamp t = 0;
  cv::Mat color;  ///< CV_8UC3 (BGR) or CV_8UC1
  cv::Mat depth;  ///< CV_32FC1, metres along the optical axis; 0 = no measurement
  /// When the depth image was captured, camera clock, ns; 0 = at t. Real RGB-D cameras pair
  /// colour with the nearest depth image: TUM fr1/rpy pairs them a median 12.3 ms apart.
  Timestamp t_depth = 0;
  std::string source;  ///< where it came from (file name, bag topic + index), for messages
  /// Work on these images done ahead, e.g. on a reader thread (FramePreparer); the estimator
  /// uses it in place of computing the same itself. Null: it computes everything.
  std::shared_ptr<const PreparedFrame> prepared;
};

/// Continuous-time IMU noise densities (the Kalibr / OpenVINS convention).
struct ImuNoise {
  double gyro_noise = 1.829e-4;   ///< gyroscope white noise, rad/s/√Hz
  double gyro_walk = 2.841e-5;    ///< gyroscope bias random walk, rad/s²/√Hz
  double accel_noise = 1.115e-3;  ///< accelerometer white noise, m/s²/√Hz
  double accel_walk = 2.764e-4;   ///< accelerometer bias random walk, m/s³/√Hz
  double rate_hz = 200.0;         ///< nominal sample rate, Hz
};

/// Everything a source knows about its sensors. Frames as in docs/conventions.md.
struct SensorCalibration {
  CameraModel camera;
  Eigen::Matrix3d R_ItoC = Eigen::Matrix3d::Identity();  ///< rotation {I} -> {C}
  Eigen::Vector3d p_IinC = Eigen::Vector3d::Zero();      ///< {I}'s origin in {C}, metres
  /// Camera-IMU time offset: t_imu = t_cam + time_offset (CID-SIMS `timeshift_CtoI`), ns.
  Timestamp time_offset = 0;
  ImuNoise imu;
  double gravity = 9.81;  ///< magnitude of gravity, m/s²
};

}  // namespace pgdvio
