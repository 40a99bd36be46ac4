#pragma once
// Calibration files in the OpenCV FileStorage format (%YAML:1.0, !!opencv-matrix) that the
// supported datasets ship, read into SensorCalibration (frames as in docs/conventions.md).
#include <Eigen/Core>
#include <string>

#include "pgdvio/core/sensor_data.hpp"

namespace pgdvio {

enum class CalibrationFormat {
  kCidSims,  ///< cam_k, cam_d, T_ItoC, timeshift_CtoI, noise densities, depth_factor
  kVcuRvi,   ///< VINS-style: projection_parameters, distortion_parameters, body_T_cam0 (C -> I)
  kOrbSlam,  ///< ORB-SLAM/TUM: Camera.fx ... DepthMapFactor; no IMU (extrinsics identity)
};

struct CalibrationFile {
  SensorCalibration calib;
  CalibrationFormat format = CalibrationFormat::kCidSims;
  double depth_scale = 0.0;  ///< raw depth units per metre given by the file, 0 if none
};

/// Reads a calibration file, detecting its format from its keys. InputError (naming the file and
/// the key) for a missing file, a parse error, a missing or malformed entry, a non-rigid transform.
CalibrationFile read_calibration_file(const std::string& path);

/// Rigid transform from 16 row-major numbers (a 4x4 [R p; 0 1]) with R checked to be a rotation
/// (within 1e-3) and re-orthonormalized. `what` names it in the InputError("file", 0, ...).
void rigid_from_row_major(const double* m16, const std::string& file, const std::string& what,
                          Eigen::Matrix3d& R, Eigen::Vector3d& p);

}  // namespace pgdvio
