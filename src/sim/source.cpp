#include "pgdvio/sim/source.hpp"

#include <string>

#include "pgdvio/sim/capture.hpp"

namespace pgdvio::sim {

SimulatedSource::SimulatedSource(const Simulation& sim)
    : sim_(sim),
      moving_(sim.geometry().has_movers() ? std::make_unique<SceneGeometry>(sim.geometry()) : nullptr),
      renderer_(moving_ ? *moving_ : sim.geometry(), sim.true_calibration().camera, sim.scene().sensors,
                stream_seed(sim.seed(), "render")) {}

RgbdFrame SimulatedSource::render_frame(std::size_t k) const {
  // A moving box is placed once per frame, at the colour exposure (within a frame the motion of
  // a walking person, ~4 cm, is left out of the rolling-shutter and blur passes).
  if (moving_) moving_->place_movers(ns_to_seconds(sim_.frame_capture_time(k) - sim_.t_begin()));
  RenderedFrame r = capture_frame(sim_, renderer_, k);
  RgbdFrame f;
  f.t = sim_.frame_stamp(k);
  f.color = std::move(r.color);
  f.depth = std::move(r.depth);
  const FaultOptions& faults = sim_.scene().faults;
  if (faults.blacked_out(ns_to_seconds(sim_.frame_capture_time(k) - sim_.t_begin()))) {
    f.color.setTo(cv::Scalar::all(0));
    f.depth.setTo(0.0f);
  } else if (sim_.depth_dropped(k)) f.depth.setTo(0.0f);
  else if (faults.depth_scale_error != 0.0) f.depth.convertTo(f.depth, CV_32FC1, 1.0 + faults.depth_scale_error);
  f.source = "simulated " + sim_.scene().name + " frame " + std::to_string(k);
  return f;
}

std::optional<SensorEvent> SimulatedSource::next() {
  const auto& imu = sim_.imu();
  const bool have_imu = next_imu_ < imu.size(), have_frame = next_frame_ < sim_.frame_count();
  if (!have_imu && !have_frame) return std::nullopt;
  // Interleave as a reader of the written folder must: by the frame's stamp plus the *written*
  // time offset (FolderSource's rule, ties to the IMU), not by the true capture time.
  const Timestamp offset = sim_.written_calibration().time_offset;
  if (have_frame && (!have_imu || sim_.frame_stamp(next_frame_) + offset < imu[next_imu_].t))
    return render_frame(next_frame_++);
  return imu[next_imu_++];
}

}  // namespace pgdvio::sim
