#pragma once
// The camera pose of an IMU pose through the extrinsics (docs/conventions.md):
//   R_GtoC = R_ItoC R_GtoI,   p_CinG = p_IinG − R_GtoCᵀ p_IinC,
// so that p_XinC = R_GtoC (x − p_CinG) = R_ItoC R_GtoI (x − p_IinG) + p_IinC.
#include <Eigen/Core>

namespace pgdvio {

struct CameraPose {
  Eigen::Matrix3d R_GtoC;
  Eigen::Vector3d p_CinG;
};

inline CameraPose camera_pose(const Eigen::Matrix3d& R_GtoI, const Eigen::Vector3d& p_IinG,
                              const Eigen::Matrix3d& R_ItoC, const Eigen::Vector3d& p_IinC) {
  CameraPose c;
  c.R_GtoC = R_ItoC * R_GtoI;
  c.p_CinG = p_IinG - c.R_GtoC.transpose() * p_IinC;
  return c;
}

}  // namespace pgdvio
