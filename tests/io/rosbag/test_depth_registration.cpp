// Depth registration and the RealSense inverse Brown-Conrady fit: an identity registration gives
// the image back; a pure sideways shift of a fronto-parallel wall moves it by f·b/z pixels; the
// fitted forward radtan model undistorts pixels to the rays the inverse model gives.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <random>

#include "camera_info.hpp"
#include "pgdvio/io/depth_registration.hpp"

namespace pgdvio {
namespace {

CameraModel pinhole(int w, int h, double f, double cx, double cy) {
  CameraModel c;
  c.width = w;
  c.height = h;
  c.fx = c.fy = f;
  c.cx = cx;
  c.cy = cy;
  return c;
}

TEST(DepthRegistration, IdentityGivesTheImageBack) {
  const CameraModel cam = pinhole(20, 15, 18.0, 9.5, 7.0);
  cv::Mat depth(15, 20, CV_32FC1);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> z(0.5f, 4.0f);
  for (int y = 0; y < 15; ++y)
    for (int x = 0; x < 20; ++x) depth.at<float>(y, x) = (x + y) % 7 == 0 ? 0.0f : z(rng);
  const DepthRegistration reg(cam, cam, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  const cv::Mat out = reg.apply(depth);
  EXPECT_EQ(cv::norm(out, depth, cv::NORM_INF), 0.0);
}

TEST(DepthRegistration, SidewaysShiftMovesAWallByFocalTimesBaselineOverDepth) {
  const CameraModel cam = pinhole(40, 30, 20.0, 19.5, 14.5);
  const cv::Mat wall(30, 40, CV_32FC1, cv::Scalar(2.0f));
  // The depth camera sits 0.3 m to the color camera's left: 20 · 0.3 / 2 = 3 pixels to the left.
  const DepthRegistration reg(cam, cam, Eigen::Matrix3d::Identity(), Eigen::Vector3d(-0.3, 0, 0));
  const cv::Mat out = reg.apply(wall);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) ASSERT_EQ(out.at<float>(y, x), x < 37 ? 2.0f : 0.0f) << x << " " << y;
}

TEST(InverseBrownConrady, FittedForwardModelUndistortsToTheSameRays) {
  // Coefficients of the order a D455 color camera reports.
  const std::array<double, 5> c = {-0.0553, 0.0655, -0.0007, 0.0009, -0.0212};
  const CameraModel base = pinhole(640, 480, 385.0, 321.2, 242.7);
  double error = 1.0;
  const CameraModel fit = ros_common::fit_forward_radtan(base, c, &error);
  // The forward model is not the exact inverse; camera_from_info accepts fits within 0.1 px, a
  // tenth of the nominal 1 px point noise. These coefficients fit to 0.067 px (at the corners).
  EXPECT_LT(error, 0.1);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 639), v(0, 479);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector2d px(u(rng), v(rng));
    const Eigen::Vector2d x((px.x() - base.cx) / base.fx, (px.y() - base.cy) / base.fy);
    const double r2 = x.squaredNorm(), f = 1 + c[0] * r2 + c[1] * r2 * r2 + c[4] * r2 * r2 * r2;
    const Eigen::Vector2d ray(x.x() * f + 2 * c[2] * x.x() * x.y() + c[3] * (r2 + 2 * x.x() * x.x()),
                              x.y() * f + 2 * c[3] * x.x() * x.y() + c[2] * (r2 + 2 * x.y() * x.y()));
    ASSERT_LT((fit.undistort(px) - ray).norm() * base.fx, 0.1) << px.transpose();
  }
}

}  // namespace
}  // namespace pgdvio
