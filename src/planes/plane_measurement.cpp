#include "pgdvio/planes/plane_measurement.hpp"

#include "pgdvio/core/assert.hpp"
#include "pgdvio/core/camera_pose.hpp"
#include "pgdvio/core/so3.hpp"

namespace pgdvio {

Vec3 predict_plane(const Mat3& R_GtoI, const Vec3& p_IinG, const Mat3& R_ItoC, const Vec3& p_IinC,
                   const Vec3& Pi_G, PlaneMeasurementJacobians* J) {
  const double d = Pi_G.norm();
  PGDVIO_ASSERT(d > 0.0);
  const Vec3 n = Pi_G / d;
  const CameraPose cam = camera_pose(R_GtoI, p_IinG, R_ItoC, p_IinC);
  // q = n (d − nᵀ p_C) = Π − n nᵀ p_C: from the camera centre to its closest point on the plane.
  const Mat3 nnT = n * n.transpose();
  const Vec3 q = Pi_G - nnT * cam.p_CinG;
  const Vec3 Pi_C = cam.R_GtoC * q;
  if (!J) return Pi_C;
  const Mat3 R_ItoG = R_GtoI.transpose();
  const Mat3 R_CtoI = R_ItoC.transpose();
  const Vec3 p_CinI = -R_CtoI * p_IinC;
  // dq/dΠ = I − [(nᵀp_C) I + n p_Cᵀ] dn/dΠ with dn/dΠ = (I − n nᵀ)/d.
  const Mat3 dn = (Mat3::Identity() - nnT) / d;
  const Mat3 dq_dPi = Mat3::Identity() - (n.dot(cam.p_CinG) * Mat3::Identity() + n * cam.p_CinG.transpose()) * dn;
  const Mat3 dPiC_dpC = -cam.R_GtoC * nnT;  // dq/dp_C = −n nᵀ
  // Clone: R_GtoC = R_ItoC Exp(−δθ) R̂_GtoI and p_C = p_IinG + R_ItoG Exp(δθ) p_CinI.
  J->d_pose.leftCols<3>() = R_ItoC * skew(R_GtoI * q) + dPiC_dpC * (-R_ItoG * skew(p_CinI));
  J->d_pose.rightCols<3>() = dPiC_dpC;
  // Extrinsics: R_ItoC = Exp(−δφ) R̂_ItoC; p_CinI = −R_CtoI p_IinC with R_CtoI = R̂_CtoI Exp(δφ).
  J->d_ext_rot = skew(Pi_C) + dPiC_dpC * (R_ItoG * R_CtoI * skew(p_IinC));
  J->d_ext_pos = dPiC_dpC * (-R_ItoG * R_CtoI);
  J->d_plane = cam.R_GtoC * dq_dPi;
  return Pi_C;
}

std::optional<Vec3> plane_in_global(const Mat3& R_GtoI, const Vec3& p_IinG, const Mat3& R_ItoC,
                                    const Vec3& p_IinC, const Vec3& Pi_C, double min_distance) {
  const double d_C = Pi_C.norm();
  if (!(d_C > 0.0)) return std::nullopt;
  const CameraPose cam = camera_pose(R_GtoI, p_IinG, R_ItoC, p_IinC);
  // The plane's points x satisfy n_Gᵀ x = d_C + n_Gᵀ p_C with n_G = R_CtoG n_C.
  Vec3 n_G = cam.R_GtoC.transpose() * (Pi_C / d_C);
  double d_G = d_C + n_G.dot(cam.p_CinG);
  if (d_G < 0.0) {  // keep d ≥ 0: the normal points away from the origin of {G}
    n_G = -n_G;
    d_G = -d_G;
  }
  if (d_G < min_distance) return std::nullopt;
  return n_G * d_G;
}

}  // namespace pgdvio
