#include <gtest/gtest.h>

#include "pgdvio/core/camera.hpp"

namespace pgdvio {
namespace {

CameraModel cid_sims_like() {
  CameraModel c;
  c.fx = 386.52;
  c.fy = 387.32;
  c.cx = 326.51;
  c.cy = 237.40;
  c.k1 = -0.045;
  c.k2 = 0.034;
  c.p1 = 0.0011;
  c.p2 = -0.0006;
  return c;
}

TEST(Camera, ProjectUnprojectRoundTrip) {
  const CameraModel cam = cid_sims_like();
  for (double u = 5; u < 635; u += 37)
    for (double v = 5; v < 475; v += 29) {
      const Eigen::Vector2d pix(u, v);
      const Eigen::Vector3d p = cam.unproject(pix, 2.5);
      EXPECT_NEAR(p.z(), 2.5, 1e-15);
      const auto back = cam.project(p);
      ASSERT_TRUE(back.has_value());
      EXPECT_LT((*back - pix).norm(), 1e-8);
    }
  EXPECT_FALSE(cam.project(Eigen::Vector3d(0, 0, -1)).has_value());
}

TEST(Camera, JacobiansMatchNumericalDifferentiation) {
  const CameraModel cam = cid_sims_like();
  const Eigen::Vector2d uv(0.31, -0.22);
  Eigen::Matrix2d J_norm;
  Eigen::Matrix<double, 2, CameraModel::kNumIntrinsics> J_lambda;
  cam.distort_and_project(uv, &J_norm, &J_lambda);
  const double h = 1e-7;
  for (int k = 0; k < 2; ++k) {
    Eigen::Vector2d d = Eigen::Vector2d::Zero();
    d(k) = h;
    const Eigen::Vector2d num =
        (cam.distort_and_project(uv + d) - cam.distort_and_project(uv - d)) / (2 * h);
    EXPECT_LT((num - J_norm.col(k)).norm(), 1e-5);
  }
  for (int k = 0; k < CameraModel::kNumIntrinsics; ++k) {
    CameraModel plus = cam, minus = cam;
    CameraModel::Intrinsics l = cam.intrinsics();
    l(k) += h;
    plus.set_intrinsics(l);
    l(k) -= 2 * h;
    minus.set_intrinsics(l);
    const Eigen::Vector2d num =
        (plus.distort_and_project(uv) - minus.distort_and_project(uv)) / (2 * h);
    EXPECT_LT((num - J_lambda.col(k)).norm(), 1e-5) << "intrinsic " << k;
  }
}

}  // namespace
}  // namespace pgdvio
