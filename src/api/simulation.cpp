#include "pgdvio/simulation.hpp"

#include <Eigen/Geometry>

#include "pgdvio/sim/scene.hpp"

namespace pgdvio {

SimulatedRecording::SimulatedRecording(const std::string& scene_file, const sim::SimulationOverrides& overrides,
                                       const std::string& sensors)
    : sim_(std::make_unique<sim::Simulation>(sim::load_scene(scene_file, sensors), overrides)),
      source_(std::make_unique<sim::SimulatedSource>(*sim_)) {}

Trajectory SimulatedRecording::ground_truth() const {
  Trajectory gt;
  for (std::size_t k = 0; k < sim_->frame_count(); ++k) {
    const sim::CameraMotion m = sim_->camera_at_frame(k);
    gt.push_back(sim_->frame_stamp(k), m.p_CinG, Eigen::Quaterniond(m.R_CtoG).normalized());
  }
  return gt;
}

}  // namespace pgdvio
