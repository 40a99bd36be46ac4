#pragma once
// The simulator as an in-process DatasetSource: IMU samples and rendered RGB-D frames in time
// order, exactly what a CID-SIMS folder written by write_cid_sims() would deliver (frames
// are rendered when next() returns them, so memory does not grow with the sequence).
//
//   pgdvio::sim::Simulation sim(pgdvio::sim::load_scene("scenes/office.yaml"));
//   pgdvio::sim::SimulatedSource source(sim);
//   while (auto e = source.next()) { ... }   // std::variant<ImuSample, RgbdFrame>
//
// calibration() is the written (possibly perturbed) calibration, as an estimator would read it;
// the truth stays in Simulation::true_calibration(). Events are ordered on the IMU clock as
// the folder reader orders a written folder: frame stamp + the written time offset (which the
// scene may perturb), ties to the IMU; frames carry their camera-clock stamps.
#include <memory>

#include "pgdvio/core/dataset_source.hpp"
#include "pgdvio/sim/renderer.hpp"
#include "pgdvio/sim/simulation.hpp"

namespace pgdvio::sim {

class SimulatedSource final : public DatasetSource {
 public:
  /// `sim` must outlive the source.
  explicit SimulatedSource(const Simulation& sim);

  const SensorCalibration& calibration() const override { return sim_.written_calibration(); }
  std::optional<SensorEvent> next() override;
  long frame_count() const override { return static_cast<long>(sim_.frame_count()); }

  /// Renders frame k of the simulation (noisy colour and depth), with the scene's faults:
  /// moving boxes placed at the frame's time, depth dropped or scaled (faults.depth_*).
  RgbdFrame render_frame(std::size_t k) const;
  const Renderer& renderer() const { return renderer_; }

 private:
  const Simulation& sim_;
  /// A copy of the geometry whose moving boxes render_frame() places per frame (scenes with
  /// dynamic objects only; the renderer reads it by reference).
  std::unique_ptr<SceneGeometry> moving_;
  Renderer renderer_;
  std::size_t next_imu_ = 0, next_frame_ = 0;
};

}  // namespace pgdvio::sim
