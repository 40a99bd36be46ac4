#pragma once
// The part of a frame's processing that depends on its images alone, not on the filter's state:
// the tracker's grey image, KLT pyramid and FAST corners, and in planes mode the planes of the
// depth image. A FramePreparer computes it ahead, on another thread than the estimator's (in
// `pgdvio run`, the reader thread that decodes the images), and attaches it to the frame; the
// estimator then uses it instead of computing the same itself, so its output does not change.
//
//   FramePreparer prep(calibration, estimator.options());   // the estimator's own options
//   prep.prepare(frame);                                      // any thread, one at a time
//   estimator.process(frame);
#include <memory>
#include <optional>
#include <vector>

#include "pgdvio/core/sensor_data.hpp"
#include "pgdvio/estimator/estimator_options.hpp"
#include "pgdvio/planes/plane_extractor.hpp"
#include "pgdvio/points/point_tracker.hpp"

namespace pgdvio {

struct PreparedFrame {
  TrackerImage image;                                 ///< PointTracker::prepare_image of the colour
  std::optional<std::vector<PlaneObservation>> planes;  ///< PlaneExtractor::extract of the depth (planes mode)
  double image_cpu_ms = 0.0;   ///< thread CPU time of making `image`, ms
  double planes_cpu_ms = 0.0;  ///< thread CPU time of extracting `planes`, ms
  std::size_t bytes() const;   ///< image data held, bytes
};

class FramePreparer {
 public:
  /// `options`: those of the estimator the frames go to (Estimator::options()), `calib` its
  /// calibration; with others the prepared data would not be what that estimator computes.
  FramePreparer(const SensorCalibration& calib, const EstimatorOptions& options);
  ~FramePreparer();
  FramePreparer(const FramePreparer&) = delete;
  FramePreparer& operator=(const FramePreparer&) = delete;

  /// Computes `frame.prepared`, unless the frame's images are not as the estimator takes them
  /// (8-bit colour and float depth in metres of the camera's size): then it is left null.
  /// Not thread-safe: one call at a time per preparer. Returns the bytes of data attached.
  std::size_t prepare(RgbdFrame& frame);

 private:
  TrackerOptions tracker_;
  int width_ = 0, height_ = 0;
  std::unique_ptr<PlaneExtractor> planes_;  ///< planes mode only
};

}  // namespace pgdvio
