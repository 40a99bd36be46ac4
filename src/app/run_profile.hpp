#pragma once
// `pgdvio run --profile`: where a run's time goes. Per stage, the wall and CPU time per frame
// (CPU of the thread that did the work): reading the IMU text, reading the image files,
// decoding them, each estimator stage, writing the output; and the share of the estimator
// thread's time spent waiting for input. Printed on stderr and kept in summary.json's `profile`.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pgdvio/estimator/estimator.hpp"
#include "run_input.hpp"

namespace pgdvio::app {

class RunProfiler {
 public:
  /// Call around each est.process(event): the time of IMU and frame events, and of each frame's
  /// estimator stages (from Estimator::timings().last once a frame has been processed).
  void begin_event();
  void end_event(const Estimator& est, bool frame);
  /// Call around the writing of the poses an event returned.
  void begin_output();
  void end_output();

  /// The table, from the input's times and the run's wall time (s) on the estimator thread.
  nlohmann::json json(const RunInput& input, double loop_wall_s) const;
  std::string table(const nlohmann::json& profile) const;

 private:
  StageTime imu_, frames_, output_;
  // Sums over processed frames: wall and thread CPU per estimator stage.
  struct Stage {
    std::string name;
    StageTime t;
  };
  std::vector<Stage> stages_;
  long frames_seen_ = 0;
  double w0_ = 0.0, c0_ = 0.0, ow0_ = 0.0, oc0_ = 0.0;
};

}  // namespace pgdvio::app
