#pragma once
// Calibration files in the OpenCV FileStorage format (%YAML:1.0, !!opencv-matrix) that the
// supported datasets ship, read into SensorCalibration (frames as in docs/conventions.md).
#include <Eigen/Core>
#include <string>

#include "pgdvio/core/sensor_data.hpp"

namespace pgdvio {

/// Largest image side accepted from a calibration or config, pixels (8K is 7680).
inline constexpr int kMaxImageSide = 16384;
/// Largest camera-IMU time offset accepted, s (real offsets are milliseconds to tens of them).
inline constexpr double kMaxTimeOffset = 1.0;

enum class CalibrationFormat {
  kCidSims,  ///< cam_k, cam_d (+ distortion_model), T_ItoC, timeshift_CtoI, noise densities, depth_factor
  kVcuRvi,   ///< VINS/camodocal: model_type, projection_parameters, distortion_parameters, body_T_cam0 (C -> I)
  kOrbSlam,  ///< ORB-SLAM/TUM: Camera.type, Camera.fx ... Camera.k3, DepthMapFactor; no IMU (extrinsics identity)
};

struct CalibrationFile {
  SensorCalibration calib;
  CalibrationFormat format = CalibrationFormat::kCidSims;
  double depth_scale = 0.0;  ///< raw depth units per metre given by the file, 0 if none
};

/// Reads a calibration file, detecting its format from its keys. InputError (naming the file and
/// the key) for a missing file, a parse error, a missing or malformed entry, a non-rigid transform.
CalibrationFile read_calibration_file(const std::string& path);

/// InputError(file, 0, "<what> ... has no inverse over the whole image") unless the camera's
/// distortion can be undistorted at every pixel (CameraModel::invertible_over_image).
void check_distortion_invertible(const CameraModel& cam, const std::string& file, const std::string& what);

/// InputError(file, 0, "calibration: ...") unless the calibration a run starts from is usable:
/// image size in [1, kMaxImageSide], finite intrinsics and distortion with positive focal
/// lengths, positive finite IMU noise densities and rate, gravity in (0, 100] m/s² and a time
/// offset within ±kMaxTimeOffset.
void check_sensor_calibration(const SensorCalibration& calib, const std::string& file);

/// Rigid transform from 16 row-major numbers (a 4x4 [R p; 0 1]) with R checked to be a rotation
/// (within 1e-3) and re-orthonormalized. `what` names it in the InputError("file", 0, ...).
void rigid_from_row_major(const double* m16, const std::string& file, const std::string& what,
                          Eigen::Matrix3d& R, Eigen::Vector3d& p);

}  // namespace pgdvio
