#pragma once
// A simulated sequence in memory, for feeding Odometry without files: the scene's IMU readings
// and rendered frames as a DatasetSource, and the ground truth `pgdvio simulate` would write to
// groundtruth.txt. The scene file is read once, at construction.
#include <memory>
#include <string>

#include "pgdvio/core/dataset_source.hpp"
#include "pgdvio/io/trajectory.hpp"
#include "pgdvio/sim/simulation.hpp"
#include "pgdvio/sim/source.hpp"

namespace pgdvio {

class SimulatedRecording {
 public:
  /// `sensors`: a preset replacing the scene's (exact, kinect_v1, realsense_d455; "" = the scene's).
  explicit SimulatedRecording(const std::string& scene_file, const sim::SimulationOverrides& overrides = {},
                              const std::string& sensors = "");
  /// The events in time order; next() renders frames as they are returned.
  DatasetSource& source() { return *source_; }
  /// The calibration as written (what an estimator is given), possibly perturbed by the scene.
  const SensorCalibration& calibration() const { return source_->calibration(); }
  /// Camera in {G} at every frame stamp (camera clock), as groundtruth.txt.
  Trajectory ground_truth() const;
  const sim::Simulation& simulation() const { return *sim_; }

 private:
  std::unique_ptr<sim::Simulation> sim_;
  std::unique_ptr<sim::SimulatedSource> source_;
};

}  // namespace pgdvio
