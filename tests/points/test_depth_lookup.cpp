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
  EXPECT_EQ(lookup_depth(d, {30, 30}, o).status, DepthStatus::kValid);  // far from the step
  // A slope within the allowed spread passes: 2 m + 1 mm per pixel.
  cv::Mat slope = flat(2.0f);
  for (int x = 0; x < slope.cols; ++x) slope.col(x).setTo(2.0f + 0.001f * x);
  EXPECT_EQ(lookup_depth(slope, {40, 30}, o).status, DepthStatus::kValid);
  // Mostly holes around a valid centre: not trusted.
  cv::Mat holes = flat(0.0f);
  holes.at<float>(30, 40) = 2.0f;
  EXPECT_EQ(lookup_depth(holes, {40, 30}, o).status, DepthStatus::kDiscontinuous);
  o.min_valid_fraction = 0.0;
  EXPECT_EQ(lookup_depth(holes, {40, 30}, o).status, DepthStatus::kValid);
}

}  // namespace
}  // namespace pgdvio
