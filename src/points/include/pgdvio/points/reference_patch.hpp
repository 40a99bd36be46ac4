#pragma once
// A feature's appearance where it was first seen, and the alignment of a later image against it.
//
// Frame-to-frame KLT matches each frame against the previous one, so its sub-pixel errors add up
// along a track like a random walk (bench_nees_rendered --depth-check: 0.8 px RMS after a few
// frames, 3.8 px after 30). Aligning against the first sighting instead bounds the error by how
// much the patch's look has changed, which does not accumulate. The model is translational
// with gain and offset (exposure changes): I(x + p) ≈ a T(x) + b over the window, solved by
// inverse-compositional Gauss-Newton (the template's gradients and Hessian are computed once).
// A camera that rolls about its axis, or moves towards the surface, turns and scales the patch
// against its first look: `align_similarity` adds an in-plane rotation and a scale to the
// translation (a similarity warp of the window, SimilarityWarp), by the same method.
//
//   ReferencePatch ref(gray, pixel, 7);              // at detection, on the grey image
//   auto r = ref.align(gray_later, klt_pixel, opts);  // r->pixel: aligned to the first look
//   auto s = ref.align_similarity(gray_later, {klt_pixel, last_A}, opts);  // s->warp: its A
#include <Eigen/Core>
#include <cmath>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <vector>

namespace pgdvio {

struct ReferenceAlignOptions {
  int iterations = 10;      ///< Gauss-Newton iterations at most, count
  double epsilon = 0.01;    ///< stop when a step is below this, pixels
  /// align_similarity: estimate the scale too; false keeps the guess's scale (rotation and shift
  /// only).
  bool estimate_scale = true;
};

/// A Gaussian prior on the log of the similarity's scale (align_similarity): a scale predicted
/// from elsewhere (the depth and the camera's motion), which a textured window can still pull away
/// from but a weak one cannot slide along. It enters the Gauss-Newton normal equations with the
/// image term weighted by the window's own residual variance (at least 1 grey level²), so a
/// window that matches badly leans on the prior more.
struct ScalePrior {
  double log_scale = 0.0;  ///< predicted log(scale), unitless
  double sigma = 0.0;      ///< its standard deviation, unitless (> 0)
};

struct ReferenceAlignment {
  Eigen::Vector2d pixel;    ///< the aligned pixel
  double ncc = 0.0;         ///< zero-mean normalized correlation of the patches there, [-1, 1]
  /// The window's linear part: template offset x (pixels from its centre) appears at pixel + A x.
  /// Identity for the translational alignment.
  Eigen::Matrix2d A = Eigen::Matrix2d::Identity();
};

/// A similarity of the image plane, x ↦ c + A x with A = [[1 + a, −b], [b, 1 + a]]: a shift c,
/// a rotation by atan2(b, 1 + a) and a scale by |(1 + a, b)|. Its parameters p = (cx, cy, a, b)
/// enter linearly, so ∂W/∂p depends on x alone.
struct SimilarityWarp {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  Eigen::Matrix2d A = Eigen::Matrix2d::Identity();

  static SimilarityWarp from_params(const Eigen::Vector4d& p);
  /// The rotation by `angle` (rad) and scale by `scale` about the origin, then the shift `c`.
  static SimilarityWarp from(const Eigen::Vector2d& c, double angle, double scale);
  Eigen::Vector4d params() const { return {c.x(), c.y(), A(0, 0) - 1.0, A(1, 0)}; }
  Eigen::Vector2d operator()(const Eigen::Vector2d& x) const { return c + A * x; }
  /// ∂W(x; p)/∂p, the same at every p.
  static Eigen::Matrix<double, 2, 4> jacobian(const Eigen::Vector2d& x);
  /// (this ∘ inner)(x) = this(inner(x)).
  SimilarityWarp compose(const SimilarityWarp& inner) const { return {c + A * inner.c, A * inner.A}; }
  SimilarityWarp inverse() const;
  double angle() const { return std::atan2(A(1, 0), A(0, 0)); }  ///< rad
  double scale() const { return std::hypot(A(0, 0), A(1, 0)); }
};

class ReferencePatch {
 public:
  ReferencePatch() = default;
  /// The (2 half + 1)² window of `gray` (CV_8UC1) centred on `pixel` (bilinear for a sub-pixel
  /// centre). `valid()` is false when the window (with one pixel for the gradients) leaves the
  /// image or has no texture.
  ReferencePatch(const cv::Mat& gray, const Eigen::Vector2d& pixel, int half);

  bool valid() const { return !values_.empty(); }

  /// The pixel of `gray` whose window best matches the template, started at `guess`;
  /// nullopt when the window leaves the image or the normal equations are singular.
  std::optional<ReferenceAlignment> align(const cv::Mat& gray, const Eigen::Vector2d& guess,
                                          const ReferenceAlignOptions& options = {}) const;

  /// The same with the window warped by a similarity (shift, in-plane rotation, scale; gain and
  /// offset as above), started at `guess` (guess.c: the pixel, guess.A: e.g. the last frame's
  /// warp); the template's offset x is sought at result.pixel + result.A x. nullopt when a
  /// sample leaves the image, the scale leaves [1/2, 2], or the window's texture cannot pin a
  /// rotation and scale down (similarity_valid() false; align() may still work).
  /// `prior` (optional, with options.estimate_scale): a Gaussian prior on the scale (ScalePrior).
  std::optional<ReferenceAlignment> align_similarity(const cv::Mat& gray, const SimilarityWarp& guess,
                                                     const ReferenceAlignOptions& options = {},
                                                     const ScalePrior* prior = nullptr) const;
  bool similarity_valid() const { return similarity_ok_; }

 private:
  /// The window `w`'s mean, the gain that scales it to the template's contrast, and their
  /// correlation; false for a flat window.
  bool photometric(const std::vector<float>& w, double& mean, double& gain, double& ncc) const;

  /// The Gauss-Newton step of align_similarity with `prior` on the scale: b the image term's
  /// right-hand side, r2 the residual's sum of squares, `scale` the window's current scale.
  Eigen::Vector4d scale_prior_step(const Eigen::Vector4d& b, double r2, double scale, const ScalePrior& prior) const;

  int half_ = 0;
  std::vector<float> values_;      ///< template minus its mean, row-major
  std::vector<float> gx_, gy_;     ///< its gradients
  float norm_ = 0.0f;              ///< ‖values_‖
  Eigen::Matrix2d H_inv_ = Eigen::Matrix2d::Zero();
  bool similarity_ok_ = false;
  Eigen::Matrix4d H4_ = Eigen::Matrix4d::Zero();      ///< Hessian of the similarity's parameters
  Eigen::Matrix4d H4_inv_ = Eigen::Matrix4d::Zero();  ///< its inverse
};

}  // namespace pgdvio
