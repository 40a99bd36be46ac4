#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "pgdvio/points/depth_lookup.hpp"

namespace pgdvio {
namespace {

cv::Mat flat(float z) { return cv::Mat(60, 80, CV_32FC1, cv::Scalar(z)); }

TEST(DepthLookup, ValidOnSmoothSurface) {
  const DepthLookupOptions o;
  const DepthSample s = lookup_depth(flat(2.0f), {40.2, 30.4}, o);
  EXPECT_EQ(s.status, DepthStatus::kValid);
  EXPECT_DOUBLE_EQ(s.depth, 2.0);
}

TEST(DepthLookup, RejectsMissingOutOfRangeAndOutside) {
  const DepthLookupOptions o;
  EXPECT_EQ(lookup_depth(flat(0.0f), {40, 30}, o).status, DepthStatus::kMissing);
  EXPECT_EQ(lookup_depth(flat(NAN), {40, 30}, o).status, DepthStatus::kMissing);
  EXPECT_EQ(lookup_depth(flat(0.1f), {40, 30}, o).status, DepthStatus::kOutOfRange);
  EXPECT_EQ(lookup_depth(flat(9.0f), {40, 30}, o).status, DepthStatus::kOutOfRange);
  EXPECT_EQ(lookup_depth(flat(2.0f), {-1, 30}, o).status, DepthStatus::kOutsideImage);
  EXPECT_EQ(lookup_depth(flat(2.0f), {40, 60}, o).status, DepthStatus::kOutsideImage);
  EXPECT_EQ(lookup_depth(cv::Mat(), {40, 30}, o).status, DepthStatus::kOutsideImage);
}

TEST(DepthLookup, RejectsDepthEdgesAndHoles) {
  DepthLookupOptions o;
  cv::Mat d = flat(2.0f);
  d.colRange(41, 80).setTo(3.0f);  // a step one pixel right of the query
  EXPECT_EQ(lookup_depth(d, {40, 30}, o).status, DepthStatus::kDiscontinuous);
  // Two pixels away a fifth of the window lies beyond the step: the median is the near side.
  const DepthSample near_edge = lookup_depth(d, {39, 30}, o);
  EXPECT_EQ(near_edge.status, DepthStatus::kValid);
  EXPECT_FLOAT_EQ(static_cast<float>(near_edge.depth), 2.0f);
  EXPECT_EQ(lookup_depth(d, {30, 30}, o).status, DepthStatus::kValid);  // far from the step
  // A slope within the tolerance passes: 2 m + 1 mm per pixel; the median is the centre's.
  cv::Mat slope = flat(2.0f);
  for (int x = 0; x < slope.cols; ++x) slope.col(x).setTo(2.0f + 0.001f * x);
  const DepthSample s = lookup_depth(slope, {40, 30}, o);
  EXPECT_EQ(s.status, DepthStatus::kValid);
  EXPECT_NEAR(s.depth, 2.04, 1e-6);
  // Mostly holes around a valid centre: not trusted.
  cv::Mat holes = flat(0.0f);
  holes.at<float>(30, 40) = 2.0f;
  EXPECT_EQ(lookup_depth(holes, {40, 30}, o).status, DepthStatus::kMissing);
  // A single hole at the centre of a smooth surface is bridged by the neighbourhood median.
  cv::Mat pinhole = flat(2.5f);
  pinhole.at<float>(30, 40) = 0.0f;
  const DepthSample b = lookup_depth(pinhole, {40, 30}, o);
  EXPECT_EQ(b.status, DepthStatus::kValid);
  EXPECT_FLOAT_EQ(static_cast<float>(b.depth), 2.5f);
  // A centre value far off its agreeing neighbours (a flying pixel) is rejected.
  cv::Mat flying = flat(2.0f);
  flying.at<float>(30, 40) = 2.5f;
  EXPECT_EQ(lookup_depth(flying, {40, 30}, o).status, DepthStatus::kDiscontinuous);
}

TEST(DepthLookup, SubpixelDepthOnSlantedPlane) {
  // A floor-like plane seen at an angle: n·X = d in the camera frame, so at pixel (u, v) the
  // depth is z = d / (n · ((u − cx)/f, (v − cy)/f, 1)), exact at every pixel centre.
  const double f = 250.0, cx = 40.0, cy = 30.0, d = 1.3;
  const Eigen::Vector3d n = Eigen::Vector3d(0.1, 0.8, 0.45).normalized();
  const auto z_at = [&](double u, double v) { return d / n.dot(Eigen::Vector3d((u - cx) / f, (v - cy) / f, 1.0)); };
  cv::Mat plane(60, 80, CV_32FC1);
  for (int y = 0; y < plane.rows; ++y)
    for (int x = 0; x < plane.cols; ++x) plane.at<float>(y, x) = static_cast<float>(z_at(x, y));
  DepthLookupOptions o;
  o.tolerance = 0.2;  // the slope is steep for the default tolerance: the geometry is under test
  const Eigen::Vector2d px(41.4, 33.35);
  const double exact = z_at(px.x(), px.y());
  const DepthSample s = lookup_depth(plane, px, o);
  ASSERT_EQ(s.status, DepthStatus::kValid);
  // On the fitted plane: within the curvature of z over the 5×5 window (z'' ≈ 2 z'²/z, about
  // 0.25 mm here) and float rounding.
  EXPECT_NEAR(s.depth, exact, 5e-4);
  // The slope is the depth gradient per pixel (central differences of the exact depth).
  const double gu = 0.5 * (z_at(px.x() + 1, px.y()) - z_at(px.x() - 1, px.y()));
  const double gv = 0.5 * (z_at(px.x(), px.y() + 1) - z_at(px.x(), px.y() - 1));
  EXPECT_NEAR(s.slope, std::hypot(gu, gv), 0.02 * std::hypot(gu, gv));
  // The nearest pixel's median is off by the slope times the sub-pixel offset, many mm here.
  o.subpixel = false;
  const DepthSample nearest = lookup_depth(plane, px, o);
  ASSERT_EQ(nearest.status, DepthStatus::kValid);
  EXPECT_NEAR(nearest.depth, z_at(41, 33), 1e-6);
  EXPECT_GT(std::abs(nearest.depth - exact), 10.0 * std::abs(s.depth - exact));
  EXPECT_GT(std::abs(nearest.depth - exact), 0.005);
}

TEST(DepthLookup, ToleratesRangeDependentNoise) {
  // 5 m with Kinect-like noise σ ≈ 0.0012 + 0.0019 (z − 0.4)² ≈ 4 cm.
  cv::Mat d(60, 80, CV_32FC1);
  cv::RNG rng(1);
  rng.fill(d, cv::RNG::NORMAL, 5.0, 0.041);
  const DepthLookupOptions o;
  int valid = 0;
  for (int v = 5; v < 55; v += 5)
    for (int u = 5; u < 75; u += 5) valid += lookup_depth(d, {u, v}, o).status == DepthStatus::kValid;
  EXPECT_GT(valid, 0.9 * 10 * 14);
}

}  // namespace
}  // namespace pgdvio
