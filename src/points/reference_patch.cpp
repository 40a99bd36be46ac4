#include "pgdvio/points/reference_patch.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <array>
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

/// Bilinear sample of `gray` at (x, y); false when it (with its interpolation neighbours) leaves
/// the image.
inline bool sample_at(const cv::Mat& gray, double x, double y, float& out) {
  const double fx0 = std::floor(x), fy0 = std::floor(y);
  const int x0 = static_cast<int>(fx0), y0 = static_cast<int>(fy0);
  if (!(x0 >= 0 && y0 >= 0 && x0 + 1 < gray.cols && y0 + 1 < gray.rows)) return false;
  const float ax = static_cast<float>(x - fx0), ay = static_cast<float>(y - fy0);
  const std::uint8_t* a = gray.ptr<std::uint8_t>(y0) + x0;
  const std::uint8_t* b = gray.ptr<std::uint8_t>(y0 + 1) + x0;
  out = (1 - ay) * ((1 - ax) * a[0] + ax * a[1]) + ay * ((1 - ax) * b[0] + ax * b[1]);
  return true;
}

}  // namespace

SimilarityWarp SimilarityWarp::from_params(const Eigen::Vector4d& p) {
  SimilarityWarp w;
  w.c = p.head<2>();
  w.A << 1.0 + p(2), -p(3), p(3), 1.0 + p(2);
  return w;
}

SimilarityWarp SimilarityWarp::from(const Eigen::Vector2d& c, double angle, double scale) {
  SimilarityWarp w;
  w.c = c;
  w.A << scale * std::cos(angle), -scale * std::sin(angle), scale * std::sin(angle), scale * std::cos(angle);
  return w;
}

Eigen::Matrix<double, 2, 4> SimilarityWarp::jacobian(const Eigen::Vector2d& x) {
  Eigen::Matrix<double, 2, 4> J;
  J << 1.0, 0.0, x.x(), -x.y(),
       0.0, 1.0, x.y(), x.x();
  return J;
}

SimilarityWarp SimilarityWarp::inverse() const {
  // A = s R: A⁻¹ = Aᵀ / s².
  const Eigen::Matrix2d Ai = A.transpose() / (A(0, 0) * A(0, 0) + A(1, 0) * A(1, 0));
  return {-Ai * c, Ai};
}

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
  // The similarity's steepest-descent images ∇T ∂W/∂p at p = 0, and their Hessian.
  Eigen::Matrix4d H4 = Eigen::Matrix4d::Zero();
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      const int i = y * side + x;
      const Eigen::Vector2d g(gx[i], gy[i]);
      const Eigen::Vector4d sd = SimilarityWarp::jacobian(Eigen::Vector2d(x - half, y - half)).transpose() * g;
      H4 += sd * sd.transpose();
    }
  // Rotation and scale need texture away from the centre as well; judged as the translation is,
  // on the Hessian with the rotation and scale columns scaled to pixels at the window's edge.
  const Eigen::Vector4d edge(1.0, 1.0, half, half);
  const Eigen::Matrix4d H4n = (1.0 / edge.array()).matrix().asDiagonal() * H4 * (1.0 / edge.array()).matrix().asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(H4n, Eigen::EigenvaluesOnly);
  if (eig.info() == Eigen::Success && eig.eigenvalues()(0) >= kMinEigenPerPixel * n) {
    similarity_ok_ = true;
    H4_ = H4;
    H4_inv_ = H4.inverse();
  }
  values_ = std::move(v);
  gx_ = std::move(gx);
  gy_ = std::move(gy);
  norm_ = static_cast<float>(std::sqrt(norm2));
  H_inv_ = H.inverse();
}

bool ReferencePatch::photometric(const std::vector<float>& w, double& mean, double& gain, double& ncc) const {
  const int n = static_cast<int>(values_.size());
  mean = 0.0;
  for (float x : w) mean += x;
  mean /= n;
  double norm2 = 0.0, dot = 0.0;
  for (int i = 0; i < n; ++i) {
    const double d = w[i] - mean;
    norm2 += d * d;
    dot += d * values_[i];
  }
  if (norm2 <= 0.0) return false;
  // Gain and offset: the current window scaled to the template's contrast, both zero-mean.
  gain = norm_ / std::sqrt(norm2);
  ncc = dot / (std::sqrt(norm2) * norm_);
  return true;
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
    double mean = 0.0, gain = 0.0;
    if (!photometric(w, mean, gain, ncc)) return std::nullopt;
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

std::optional<ReferenceAlignment> ReferencePatch::align_similarity(const cv::Mat& gray, const SimilarityWarp& guess,
                                                                   const ReferenceAlignOptions& options,
                                                                   const ScalePrior* prior) const {
  if (!valid() || !similarity_ok_) return std::nullopt;
  const int side = 2 * half_ + 1, n = side * side;
  SimilarityWarp W = guess;
  std::vector<float> w(static_cast<size_t>(n));
  double ncc = 0.0;
  for (int it = 0; it < options.iterations; ++it) {
    const double s = W.scale();
    if (!(s >= 0.5 && s <= 2.0)) return std::nullopt;
    // The window under the current warp: offset (x, y) of the template at W(x, y).
    for (int y = 0; y < side; ++y) {
      const double oy = y - half_;
      for (int x = 0; x < side; ++x) {
        const Eigen::Vector2d q = W(Eigen::Vector2d(x - half_, oy));
        float& o = w[static_cast<size_t>(y * side + x)];
        if (!sample_at(gray, q.x(), q.y(), o)) return std::nullopt;
      }
    }
    double mean = 0.0, gain = 0.0;
    if (!photometric(w, mean, gain, ncc)) return std::nullopt;
    Eigen::Vector4d b = Eigen::Vector4d::Zero();
    double r2 = 0.0;  // the residual's sum of squares (ScalePrior)
    for (int y = 0; y < side; ++y) {
      const double oy = y - half_;
      for (int x = 0; x < side; ++x) {
        const int i = y * side + x;
        const double r = gain * (w[i] - mean) - values_[i];
        r2 += r * r;
        const double ox = x - half_, gxr = gx_[i] * r, gyr = gy_[i] * r;
        b(0) += gxr;
        b(1) += gyr;
        b(2) += gxr * ox + gyr * oy;
        b(3) += gyr * ox - gxr * oy;
      }
    }
    // Inverse compositional: Δp warps the template onto the window, so the window's warp takes
    // its inverse: W ← W ∘ W(Δp)⁻¹.
    Eigen::Vector4d dp;
    SimilarityWarp step;
    if (options.estimate_scale) {
      dp = prior ? scale_prior_step(b, r2, W.scale(), *prior) : Eigen::Vector4d(H4_inv_ * b);
      step = SimilarityWarp::from_params(dp);
    } else {
      // Shift and rotation alone: the 3 x 3 normal equations without the scale's row and column,
      // and the step made a pure rotation.
      constexpr std::array<int, 3> kNoScale{0, 1, 3};
      const Eigen::Matrix3d H3 = H4_(kNoScale, kNoScale);
      const Eigen::Vector3d d3 = H3.ldlt().solve(Eigen::Vector3d(b(0), b(1), b(3)));
      dp = Eigen::Vector4d(d3(0), d3(1), 0.0, d3(2));
      step = SimilarityWarp::from(dp.head<2>(), std::atan(d3(2)), 1.0);
    }
    W = W.compose(step.inverse());
    // The step's largest move of a window sample, pixels.
    const double moved = dp.head<2>().norm() + half_ * dp.tail<2>().norm();
    if (moved < options.epsilon) break;
  }
  return ReferenceAlignment{W.c, ncc, W.A};
}

Eigen::Vector4d ReferencePatch::scale_prior_step(const Eigen::Vector4d& b, double r2, double scale,
                                                 const ScalePrior& prior) const {
  // Σ (sd·Δp − r)² / σ_I² + (log s_W − a − μ)² / σ², with a ≈ the step's log scale (the window's
  // warp composes the step's inverse), times σ_I²: (H + λ e₂e₂ᵀ) Δp = b + λ (log s_W − μ) e₂, λ =
  // σ_I² / σ². σ_I² is the window's residual variance, at least 1 grey level².
  const int n = static_cast<int>(values_.size());
  const double var_image = std::max(1.0, r2 / std::max(1, n - 4));
  const double lambda = var_image / (prior.sigma * prior.sigma);
  Eigen::Matrix4d H = H4_;
  Eigen::Vector4d rhs = b;
  H(2, 2) += lambda;
  rhs(2) += lambda * (std::log(scale) - prior.log_scale);
  return H.ldlt().solve(rhs);
}

}  // namespace pgdvio
