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
  double min_valid_fraction = 0.6;   ///< share of neighbourhood pixels that must hold a depth
  double max_spread = 0.03;          ///< allowed max-min spread in the neighbourhood, metres ...
  double max_relative_spread = 0.02; ///< ... plus this fraction of the depth (noise grows with z)

  template <class V>
  void visit(V& v) {
    v("min_depth", min_depth, "nearest usable depth, metres");
    v("max_depth", max_depth, "farthest usable depth, metres");
    v("window_radius", window_radius, "half size of the neighbourhood checked, pixels");
    v("min_valid_fraction", min_valid_fraction, "share of neighbourhood pixels with a depth");
    v("max_spread", max_spread, "allowed depth spread in the neighbourhood, metres");
    v("max_relative_spread", max_relative_spread, "extra allowed spread per metre of depth");
  }
};

/// Why a look-up failed (counted by the tracker).
enum class DepthStatus { kValid, kOutsideImage, kMissing, kOutOfRange, kDiscontinuous };

struct DepthSample {
  DepthStatus status = DepthStatus::kMissing;
  double depth = 0.0;  ///< metres along the optical axis; meaningful only when status is kValid
};

/// Looks up the depth at `pixel` (nearest pixel) of a CV_32FC1 depth image in metres (0 = none).
/// Rejects missing (0 / NaN), out-of-range and discontinuous (neighbourhood spread) depth.
DepthSample lookup_depth(const cv::Mat& depth, const Eigen::Vector2d& pixel,
                         const DepthLookupOptions& options);

}  // namespace pgdvio
