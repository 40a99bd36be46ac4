#include "pgdvio/points/reference_patch.hpp"

#include <Eigen/LU>
#include <cmath>

namespace pgdvio {

namespace {

/// Bilinear samples of `gray` on the (2 half + 1 + 2 pad)² grid centred on `c`, row-major;
/// false when the grid (plus the interpolation neighbour) leaves the image.
bool sample_window(const cv::Mat& gray, const Eigen::Vector2d& c, int half, int pad, std::vector<float>& out) {
  const int r = half + pad;
  const double fx0 = std::floor(c.x()), fy0 = std::floor(c.y());
  const int x0 = static_cast<int>(fx0) - r, y0 = static_cast<int>(fy0) - r;
  const int side = 2 * r + 1;
  if (!(x0 >= 0 && y0 >= 0 && x0 + side < gray.cols && y0 + side < gray.rows)) return false;
  // One sub-pixel offset for the whole window: four weights shared by every sample.
  const float ax = static_cast<float>(c.x() - fx0), ay = static_cast<float>(c.y() - fy0);
  const float w00 = (1 - ax) * (1 - ay), w01 = ax * (1 - ay), w10 = (1 - ax) * ay, w11 = ax * ay;
  out.resize(static_cast<size_t>(side * side));
  for (int y = 0; y < side; ++y) {
    const std::uint8_t* a = gray.ptr<std::uint8_t>(y0 + y) + x0;
    const std::uint8_t* b = gray.ptr<std::uint8_t>(y0 + y + 1) + x0;
    float* o = out.data() + y * side;
    for (int x = 0; x < side; ++x) o[x] = w00 * a[x] + w01 * a[x + 1] + w10 * b[x] + w11 * b[x + 1];
  }
  return true;
}

}  // namespace

ReferencePatch::ReferencePatch(const cv::Mat& gray, const Eigen::Vector2d& pixel, int half) : half_(half) {
  std::vector<float> w;
  if (gray.type() != CV_8UC1 || !sample_window(gray, pixel, half, 1, w)) return;
  const int side = 2 * half + 1, wide = side + 2, n = side * side;
  std::vector<float> v(static_cast<size_t>(n)), gx(v.size()), gy(v.size());
  double mean = 0.0;
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      const int i = y * side + x, j = (y + 1) * wide + (x + 1);
      v[i] = w[j];
      gx[i] = 0.5f * (w[j + 1] - w[j - 1]);
      gy[i] = 0.5f * (w[j + wide] - w[j - wide]);
      mean += v[i];
    }
  mean /= n;
  Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
  double norm2 = 0.0;
  for (int i = 0; i < n; ++i) {
    v[i] -= static_cast<float>(mean);
    norm2 += double(v[i]) * v[i];
    H(0, 0) += double(gx[i]) * gx[i];
    H(0, 1) += double(gx[i]) * gy[i];
    H(1, 1) += double(gy[i]) * gy[i];
  }
  H(1, 0) = H(0, 1);
  // A flat window, or one textured along a single direction, cannot pin a point down.
  constexpr double kMinEigenPerPixel = 1e-2;  // grey levels² per pixel
  if (norm2 <= 0.0 || H.determinant() <= 0.0 ||
      0.5 * (H.trace() - std::sqrt(std::pow(H(0, 0) - H(1, 1), 2) + 4 * H(0, 1) * H(0, 1))) < kMinEigenPerPixel * n)
    return;
  values_ = std::move(v);
  gx_ = std::move(gx);
  gy_ = std::move(gy);
  norm_ = static_cast<float>(std::sqrt(norm2));
  H_inv_ = H.inverse();
}

std::optional<ReferenceAlignment> ReferencePatch::align(const cv::Mat& gray, const Eigen::Vector2d& guess,
                                                        const ReferenceAlignOptions& options) const {
  if (!valid()) return std::nullopt;
  const int n = static_cast<int>(values_.size());
  Eigen::Vector2d p = guess;
  std::vector<float> w;
  double ncc = 0.0;
  for (int it = 0; it < options.iterations; ++it) {
    if (!sample_window(gray, p, half_, 0, w)) return std::nullopt;
    double mean = 0.0;
    for (float x : w) mean += x;
    mean /= n;
    double norm2 = 0.0, dot = 0.0;
    for (int i = 0; i < n; ++i) {
      const double d = w[i] - mean;
      norm2 += d * d;
      dot += d * values_[i];
    }
    if (norm2 <= 0.0) return std::nullopt;
    // Gain and offset: the current window scaled to the template's contrast, both zero-mean.
    const double gain = norm_ / std::sqrt(norm2);
    ncc = dot / (std::sqrt(norm2) * norm_);
    Eigen::Vector2d b = Eigen::Vector2d::Zero();
    for (int i = 0; i < n; ++i) {
      const double r = gain * (w[i] - mean) - values_[i];
      b.x() += gx_[i] * r;
      b.y() += gy_[i] * r;
    }
    // Inverse compositional: the step solves for the template's shift, so the window moves back.
    const Eigen::Vector2d step = H_inv_ * b;
    p -= step;
    if (step.norm() < options.epsilon) break;
  }
  return ReferenceAlignment{p, ncc};
}

}  // namespace pgdvio
