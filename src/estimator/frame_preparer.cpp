#include "pgdvio/estimator/frame_preparer.hpp"

#include "pgdvio/points/stage_clock.hpp"

namespace pgdvio {

std::size_t PreparedFrame::bytes() const {
  std::size_t n = image.bytes();
  if (planes)
    for (const PlaneObservation& p : *planes) n += sizeof(p) + p.hull.size() * sizeof(p.hull[0]);
  return n;
}

FramePreparer::FramePreparer(const SensorCalibration& calib, const EstimatorOptions& options)
    : tracker_(options.tracker), width_(calib.camera.width), height_(calib.camera.height) {
  // The estimator's extractor has the same camera and options (Estimator's constructor).
  if (options.use_planes()) planes_ = std::make_unique<PlaneExtractor>(calib.camera, options.plane_extractor);
}

FramePreparer::~FramePreparer() = default;

std::size_t FramePreparer::prepare(RgbdFrame& frame) {
  // A frame the estimator's caller would refuse (Odometry::add_frame) is left to it, so the
  // error is the same; so is 16-bit depth, which it converts to metres first.
  const cv::Mat &c = frame.color, &d = frame.depth;
  if (c.empty() || (c.type() != CV_8UC3 && c.type() != CV_8UC1) || c.cols != width_ || c.rows != height_ ||
      d.size() != c.size() || d.type() != CV_32FC1)
    return 0;
  auto p = std::make_shared<PreparedFrame>();
  double c0 = thread_cpu_ms();
  p->image = PointTracker::prepare_image(frame.color, tracker_);
  p->image_cpu_ms = thread_cpu_ms() - c0;
  if (planes_) {
    c0 = thread_cpu_ms();
    p->planes = planes_->extract(frame.depth);
    p->planes_cpu_ms = thread_cpu_ms() - c0;
  }
  const std::size_t bytes = p->bytes();
  frame.prepared = std::move(p);
  return bytes;
}

}  // namespace pgdvio
