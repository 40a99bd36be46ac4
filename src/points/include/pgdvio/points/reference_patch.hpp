#pragma once
// A feature's appearance where it was first seen, and the alignment of a later image against it.
//
// Frame-to-frame KLT matches each frame against the previous one, so its sub-pixel errors add up
// along a track like a random walk (bench_nees_rendered --depth-check: 0.8 px RMS after a few
// frames, 3.8 px after 30). Aligning against the first sighting instead bounds the error by how
// much the patch's look has changed, which does not accumulate. The model is translational
// with gain and offset (exposure changes): I(x + p) ≈ a T(x) + b over the window, solved by
// inverse-compositional Gauss-Newton (the template's gradients and Hessian are computed once).
//
//   ReferencePatch ref(gray, pixel, 7);              // at detection, on the grey image
//   auto r = ref.align(gray_later, klt_pixel, opts);  // r->pixel: aligned to the first look
#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <vector>

namespace pgdvio {

struct ReferenceAlignOptions {
  int iterations = 10;      ///< Gauss-Newton iterations at most, count
  double epsilon = 0.01;    ///< stop when a step is below this, pixels
};

struct ReferenceAlignment {
  Eigen::Vector2d pixel;    ///< the aligned pixel
  double ncc = 0.0;         ///< zero-mean normalized correlation of the patches there, [-1, 1]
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

 private:
  int half_ = 0;
  std::vector<float> values_;      ///< template minus its mean, row-major
  std::vector<float> gx_, gy_;     ///< its gradients
  float norm_ = 0.0f;              ///< ‖values_‖
  Eigen::Matrix2d H_inv_ = Eigen::Matrix2d::Zero();
};

}  // namespace pgdvio
