#include "pgdvio/drift/constraint_check.hpp"

#include <Eigen/Eigenvalues>

#include "pgdvio/drift/de_drift_update.hpp"

namespace pgdvio {

Vec3 correction_information(const std::vector<const PlanePatch*>& planes, const Vec3& up_G) {
  if (planes.empty()) return Vec3::Zero();
  const Vec3 a = up_G.normalized();
  // The normal matrix of align_planes at the identity (de_drift_update.hpp).
  std::vector<Vec3> Pi;
  Pi.reserve(planes.size());
  for (const PlanePatch* p : planes) Pi.push_back(p->n * p->d);
  const double lever = yaw_lever_arm(Pi, a);
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  for (const PlanePatch* p : planes) {
    const Vec3 n = p->n.normalized();
    const Eigen::Matrix<double, 3, 4> J = yaw_translation_jacobian(n * p->d, n, a, lever);
    A += J.transpose() * J;
  }
  // The yaw and the translation across gravity: S = [e_ψ, (0, u), (0, v)] with u, v ⊥ a.
  const Vec3 u = a.unitOrthogonal(), v = a.cross(u);
  Eigen::Matrix<double, 4, 3> S = Eigen::Matrix<double, 4, 3>::Zero();
  S(0, 0) = 1.0;
  S.block<3, 1>(1, 1) = u;
  S.block<3, 1>(1, 2) = v;
  const Eigen::Matrix3d A_h = S.transpose() * A * S;
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(A_h, Eigen::EigenvaluesOnly).eigenvalues();
}

}  // namespace pgdvio
