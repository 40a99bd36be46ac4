// The closest-point plane measurement of Sec. III-E (Eq. 15): its geometry, its inverse, every
// Jacobian against central differences with the state's own retractions, and that a global yaw or
// translation of pose and plane together leaves it unchanged (H N = 0).
#include <gtest/gtest.h>

#include <random>

#include "pgdvio/core/so3.hpp"
#include "pgdvio/planes/plane_measurement.hpp"

namespace pgdvio {
namespace {

struct Rig {
  Mat3 R_GtoI, R_ItoC;
  Vec3 p_IinG, p_IinC, Pi_G;
};

Rig random_rig(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  auto v = [&] { return Vec3(n(rng), n(rng), n(rng)); };
  Rig s;
  s.R_GtoI = exp_so3(v());
  s.R_ItoC = exp_so3(0.1 * v());
  s.p_IinG = v();
  s.p_IinC = 0.05 * v();
  s.Pi_G = v().normalized() * (2.0 + std::abs(n(rng)));
  return s;
}

Vec3 h(const Rig& s) { return predict_plane(s.R_GtoI, s.p_IinG, s.R_ItoC, s.p_IinC, s.Pi_G); }

TEST(PlaneMeasurement, IsTheClosestPointToTheCameraInItsFrame) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    const Rig s = random_rig(rng);
    const Vec3 Pi_C = h(s);
    // Points of the plane, taken to {C}: each has the same projection onto Π_C's direction, |Π_C|.
    const Vec3 n = s.Pi_G.normalized();
    const Vec3 u = n.unitOrthogonal(), w = n.cross(u);
    const Mat3 R_GtoC = s.R_ItoC * s.R_GtoI;
    const Vec3 p_CinG = s.p_IinG - R_GtoC.transpose() * s.p_IinC;
    for (double a : {-3.0, 0.0, 2.0})
      for (double b : {-1.0, 4.0}) {
        const Vec3 x_G = s.Pi_G + a * u + b * w;
        const Vec3 x_C = R_GtoC * (x_G - p_CinG);
        EXPECT_NEAR(x_C.dot(Pi_C.normalized()), Pi_C.norm(), 1e-12);
      }
    const auto back = plane_in_global(s.R_GtoI, s.p_IinG, s.R_ItoC, s.p_IinC, Pi_C);
    ASSERT_TRUE(back.has_value());
    EXPECT_LT((*back - s.Pi_G).norm(), 1e-12);
  }
}

TEST(PlaneMeasurement, InverseRejectsDegeneratePlanes) {
  const Mat3 I = Mat3::Identity();
  EXPECT_FALSE(plane_in_global(I, Vec3::Zero(), I, Vec3::Zero(), Vec3::Zero()).has_value());
  // Camera 1 m in front of a plane through the origin of {G}: no closest-point form.
  EXPECT_FALSE(plane_in_global(I, Vec3(0, 0, -1), I, Vec3::Zero(), Vec3(0, 0, 1)).has_value());
  EXPECT_TRUE(plane_in_global(I, Vec3(0, 0, -1), I, Vec3::Zero(), Vec3(0, 0, 1.5)).has_value());
}

TEST(PlaneMeasurement, JacobiansMatchCentralDifferences) {
  std::mt19937 rng(2);
  const double eps = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    const Rig s = random_rig(rng);
    PlaneMeasurementJacobians J;
    predict_plane(s.R_GtoI, s.p_IinG, s.R_ItoC, s.p_IinC, s.Pi_G, &J);
    // One column at a time: perturb with the state's retraction, difference h.
    auto column = [&](auto perturb) {
      Rig a = s, b = s;
      perturb(a, eps);
      perturb(b, -eps);
      return Vec3((h(a) - h(b)) / (2 * eps));
    };
    for (int i = 0; i < 3; ++i) {
      const Vec3 e = Vec3::Unit(i);
      const Vec3 th = column([&](Rig& x, double d) { x.R_GtoI = exp_so3(-d * e) * x.R_GtoI; });
      const Vec3 p = column([&](Rig& x, double d) { x.p_IinG += d * e; });
      const Vec3 er = column([&](Rig& x, double d) { x.R_ItoC = exp_so3(-d * e) * x.R_ItoC; });
      const Vec3 ep = column([&](Rig& x, double d) { x.p_IinC += d * e; });
      const Vec3 pl = column([&](Rig& x, double d) { x.Pi_G += d * e; });
      EXPECT_LT((J.d_pose.col(i) - th).norm(), 1e-7) << "d_theta " << i;
      EXPECT_LT((J.d_pose.col(3 + i) - p).norm(), 1e-7) << "d_p " << i;
      EXPECT_LT((J.d_ext_rot.col(i) - er).norm(), 1e-7) << "d_ext_rot " << i;
      EXPECT_LT((J.d_ext_pos.col(i) - ep).norm(), 1e-7) << "d_ext_pos " << i;
      EXPECT_LT((J.d_plane.col(i) - pl).norm(), 1e-7) << "d_plane " << i;
    }
  }
}

// A rotation φ about gravity e_z of everything: δθ = R_GtoI e_z φ, δp = −⌊p⌋ e_z φ,
// δΠ = −⌊Π⌋ e_z φ; a translation t: δp = t, δΠ = n nᵀ t (the plane's distance changes by n·t).
TEST(PlaneMeasurement, GlobalYawAndTranslationAreInTheNullspace) {
  std::mt19937 rng(3);
  const Vec3 e = Vec3::UnitZ();
  for (int trial = 0; trial < 10; ++trial) {
    const Rig s = random_rig(rng);
    PlaneMeasurementJacobians J;
    predict_plane(s.R_GtoI, s.p_IinG, s.R_ItoC, s.p_IinC, s.Pi_G, &J);
    const Vec3 yaw = J.d_pose.leftCols<3>() * (s.R_GtoI * e) + J.d_pose.rightCols<3>() * (-skew(s.p_IinG) * e) +
                     J.d_plane * (-skew(s.Pi_G) * e);
    EXPECT_LT(yaw.norm(), 1e-12);
    const Vec3 n = s.Pi_G.normalized();
    const Mat3 trans = J.d_pose.rightCols<3>() + J.d_plane * (n * n.transpose());
    EXPECT_LT(trans.norm(), 1e-12);
  }
}

}  // namespace
}  // namespace pgdvio
