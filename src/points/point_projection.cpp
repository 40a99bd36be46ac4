#include "pgdvio/points/point_projection.hpp"

#include "pgdvio/core/so3.hpp"

namespace pgdvio {

std::optional<Vec2> project_point(const Mat3& R_GtoI, const Vec3& p_IinG, const Mat3& R_ItoC,
                                  const Vec3& p_IinC, const CameraModel& camera,
                                  const Vec3& p_FinG, PointProjectionJacobians* J,
                                  double min_depth) {
  const Vec3 p_FinI = R_GtoI * (p_FinG - p_IinG);
  const Vec3 p_FinC = R_ItoC * p_FinI + p_IinC;
  if (p_FinC.z() <= min_depth) return std::nullopt;
  const double iz = 1.0 / p_FinC.z();
  const Vec2 uv(p_FinC.x() * iz, p_FinC.y() * iz);
  if (!J) return camera.distort_and_project(uv);
  Eigen::Matrix2d d_pix_d_uv;
  const Vec2 pixel = camera.distort_and_project(uv, &d_pix_d_uv, &J->d_intrinsics);
  Eigen::Matrix<double, 2, 3> d_uv_d_pc;
  d_uv_d_pc << iz, 0.0, -uv.x() * iz, 0.0, iz, -uv.y() * iz;
  const Eigen::Matrix<double, 2, 3> d_pix_d_pc = d_pix_d_uv * d_uv_d_pc;
  const Eigen::Matrix<double, 2, 3> d_pix_d_pi = d_pix_d_pc * R_ItoC;
  // R_GtoI = (I − [δθ]×) R̂_GtoI  =>  δp_FinI = [p_FinI]× δθ.
  J->d_pose.leftCols<3>() = d_pix_d_pi * skew(p_FinI);
  J->d_pose.rightCols<3>() = -d_pix_d_pi * R_GtoI;
  // R_ItoC = (I − [δφ]×) R̂_ItoC  =>  δp_FinC = [R_ItoC p_FinI]× δφ.
  J->d_ext_rot = d_pix_d_pc * skew(R_ItoC * p_FinI);
  J->d_ext_pos = d_pix_d_pc;
  J->d_feature = d_pix_d_pi * R_GtoI;
  return pixel;
}

double predict_depth(const Mat3& R_GtoI, const Vec3& p_IinG, const Mat3& R_ItoC,
                     const Vec3& p_IinC, const Vec3& p_FinG, PointDepthJacobians* J) {
  const Vec3 p_FinI = R_GtoI * (p_FinG - p_IinG);
  const double z = R_ItoC.row(2).dot(p_FinI) + p_IinC.z();
  if (J) {
    // Row 2 of the p_FinC Jacobians used by project_point.
    const Eigen::RowVector3d e3_R = R_ItoC.row(2);
    J->d_pose.leftCols<3>() = e3_R * skew(p_FinI);
    J->d_pose.rightCols<3>() = -e3_R * R_GtoI;
    J->d_ext_rot = skew(R_ItoC * p_FinI).row(2);
    J->d_ext_pos = Eigen::RowVector3d(0.0, 0.0, 1.0);
    J->d_feature = e3_R * R_GtoI;
  }
  return z;
}

}  // namespace pgdvio
