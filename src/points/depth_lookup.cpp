#include "pgdvio/points/depth_lookup.hpp"

#include <algorithm>
#include <cmath>

#include "pgdvio/core/assert.hpp"

namespace pgdvio {

namespace {
bool usable(float d) { return std::isfinite(d) && d > 0.0f; }
}  // namespace

DepthSample lookup_depth(const cv::Mat& depth, const Eigen::Vector2d& pixel,
                         const DepthLookupOptions& o) {
  PGDVIO_ASSERT(depth.empty() || depth.type() == CV_32FC1);
  DepthSample out;
  const int u = static_cast<int>(std::lround(pixel.x()));
  const int v = static_cast<int>(std::lround(pixel.y()));
  if (depth.empty() || u < 0 || v < 0 || u >= depth.cols || v >= depth.rows) {
    out.status = DepthStatus::kOutsideImage;
    return out;
  }
  const float center = depth.at<float>(v, u);
  if (!usable(center)) return out;  // kMissing
  if (center < o.min_depth || center > o.max_depth) {
    out.status = DepthStatus::kOutOfRange;
    return out;
  }
  // Neighbourhood check: a corner on a depth edge mixes foreground and background; such a value
  // (or one next to many holes) would put the point on the wrong surface.
  const int r = std::max(0, o.window_radius);
  int total = 0, valid = 0;
  float lo = center, hi = center;
  for (int y = std::max(0, v - r); y <= std::min(depth.rows - 1, v + r); ++y) {
    const float* row = depth.ptr<float>(y);
    for (int x = std::max(0, u - r); x <= std::min(depth.cols - 1, u + r); ++x) {
      ++total;
      if (!usable(row[x])) continue;
      ++valid;
      lo = std::min(lo, row[x]);
      hi = std::max(hi, row[x]);
    }
  }
  const double allowed = o.max_spread + o.max_relative_spread * center;
  if (valid < o.min_valid_fraction * total || hi - lo > allowed) {
    out.status = DepthStatus::kDiscontinuous;
    return out;
  }
  out.status = DepthStatus::kValid;
  out.depth = center;
  return out;
}

}  // namespace pgdvio
