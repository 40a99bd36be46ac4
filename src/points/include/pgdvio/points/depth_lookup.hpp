#pragma once
// Depth of a tracked corner, read from the registered depth image (Sec. III-C: the depth that the
// triangulation fuses). A corner sits on an intensity edge, which is often a depth edge too, so a
// value is only trusted when its neighbourhood agrees with it.
#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <optional>

namespace pgdvio {

struct DepthLookupOptions {
  double min_depth = 0.3;            ///< nearest usable depth, metres
  double max_depth = 6.0;            ///< farthest usable depth, metres
  int window_radius = 2;             ///< half size of the neighbourhood checked, pixels
  double min_valid_fraction = 0.5;   ///< share of neighbourhood pixels that must hold a depth
  /// A neighbour agrees with the local median when within tolerance + tolerance_quadratic · z²,
  /// metres: about 3σ of structured-light / active-stereo noise, far below a real depth edge.
  double tolerance = 0.02;
  double tolerance_quadratic = 0.008;  ///< range-dependent part of the tolerance, m per m²
  double min_inlier_fraction = 0.75;   ///< share of valid neighbours that must agree
  /// Read the depth at the feature's sub-pixel position on the plane fitted to the agreeing
  /// neighbours, instead of the median at the nearest pixel. On a slanted surface (a floor or a
  /// wall seen at an angle) the nearest pixel is up to half a pixel off, the same way frame after
  /// frame while the feature sits still in the image. On rendered images (bench_nees_rendered
  /// --depth-check 1) it cuts the depth error's RMS from 0.38 to 0.28 of the depth model's σ.
  bool subpixel = true;

  template <class V>
  void visit(V& v) {
    v("min_depth", min_depth, "nearest usable depth, metres");
    v("max_depth", max_depth, "farthest usable depth, metres");
    v("window_radius", window_radius, "half size of the neighbourhood checked, pixels");
    v("min_valid_fraction", min_valid_fraction, "share of neighbourhood pixels with a depth");
    v("tolerance", tolerance, "agreement with the local median, constant part, metres");
    v("tolerance_quadratic", tolerance_quadratic, "agreement tolerance growth, m per m^2");
    v("min_inlier_fraction", min_inlier_fraction, "share of valid neighbours that must agree");
    v("subpixel", subpixel, "depth at the sub-pixel position on the neighbours' fitted plane");
  }
};

/// Why a look-up failed (counted by the tracker).
enum class DepthStatus { kValid, kOutsideImage, kMissing, kOutOfRange, kDiscontinuous };

struct DepthSample {
  DepthStatus status = DepthStatus::kMissing;
  double depth = 0.0;  ///< metres along the optical axis; meaningful only when status is kValid
  /// Magnitude of the depth gradient of the agreeing neighbours, metres per pixel: how much the
  /// depth changes when the feature's pixel is off by one (a pixel error becomes a depth error).
  double slope = 0.0;
};

/// Looks up the depth at `pixel` (nearest pixel) of a CV_32FC1 depth image in metres (0 = none).
/// The value is the median of the valid neighbourhood (so a single-pixel hole is bridged); it is
/// rejected when too few neighbours hold a depth (missing), when it is out of range, or when the
/// neighbours disagree with it (a depth discontinuity: foreground and background mixed). With
/// `subpixel`, a valid value is the plane fitted to the agreeing neighbours at `pixel`.
DepthSample lookup_depth(const cv::Mat& depth, const Eigen::Vector2d& pixel,
                         const DepthLookupOptions& options);

}  // namespace pgdvio
