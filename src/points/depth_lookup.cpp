#include "pgdvio/points/depth_lookup.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Cholesky>

#include "pgdvio/core/assert.hpp"

namespace pgdvio {

namespace {

bool usable(float d) { return std::isfinite(d) && d > 0.0f; }

/// Least-squares plane z = a + gx dx + gy dy through the neighbours (offsets from the centre
/// pixel) that agree with the median; false when they do not span a plane.
bool fit_plane(const float* z, const int* dx, const int* dy, int n, double median, double tol,
               Eigen::Vector3d& abc) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    if (std::abs(z[i] - median) > tol) continue;
    const Eigen::Vector3d row(1.0, dx[i], dy[i]);
    A += row * row.transpose();
    b += row * (z[i] - median);  // about the median: better conditioned in float depth
  }
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 1e-9)) return false;
  abc = ldlt.solve(b);
  abc(0) += median;
  return true;
}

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
  const int r = std::max(0, o.window_radius);
  constexpr int kMaxSide = 15;  // a 15x15 window is far beyond any sensible radius
  PGDVIO_ASSERT(2 * r + 1 <= kMaxSide);
  std::array<float, kMaxSide * kMaxSide> vals, sorted;
  std::array<int, kMaxSide * kMaxSide> dxs, dys;
  int total = 0, valid = 0;
  for (int y = std::max(0, v - r); y <= std::min(depth.rows - 1, v + r); ++y) {
    const float* row = depth.ptr<float>(y);
    for (int x = std::max(0, u - r); x <= std::min(depth.cols - 1, u + r); ++x) {
      ++total;
      if (!usable(row[x])) continue;
      dxs[valid] = x - u;
      dys[valid] = y - v;
      vals[valid++] = row[x];
    }
  }
  if (valid == 0 || valid < o.min_valid_fraction * total) return out;  // kMissing
  std::copy(vals.begin(), vals.begin() + valid, sorted.begin());
  std::nth_element(sorted.begin(), sorted.begin() + valid / 2, sorted.begin() + valid);
  const double median = sorted[valid / 2];
  if (median < o.min_depth || median > o.max_depth) {
    out.status = DepthStatus::kOutOfRange;
    return out;
  }
  // A corner on a depth edge sees two surfaces: many neighbours then lie far from the median
  // and the value would put the point on the wrong one. Sensor noise stays within tolerance.
  const double tol = o.tolerance + o.tolerance_quadratic * median * median;
  int agree = 0;
  for (int i = 0; i < valid; ++i) agree += std::abs(vals[i] - median) <= tol;
  const float center = depth.at<float>(v, u);
  if (agree < o.min_inlier_fraction * valid || (usable(center) && std::abs(center - median) > tol)) {
    out.status = DepthStatus::kDiscontinuous;
    return out;
  }
  out.status = DepthStatus::kValid;
  out.depth = median;
  Eigen::Vector3d abc;
  if (fit_plane(vals.data(), dxs.data(), dys.data(), valid, median, tol, abc)) {
    out.slope = abc.tail<2>().norm();
    if (o.subpixel) {
      const double z = abc(0) + abc(1) * (pixel.x() - u) + abc(2) * (pixel.y() - v);
      if (z >= o.min_depth && z <= o.max_depth) out.depth = z;
    }
  }
  return out;
}

}  // namespace pgdvio
