// Feeding pgdvio from your own program. The sensor data here comes from a simulated sequence
// (or a recording on disk); a program with its own sensors makes the same ImuSample and
// RgbdFrame values and calls the same add_imu / add_frame.
//
//   pgdvio_example SCENE.yaml SECONDS [--mode M] [--max-ate METRES]   simulate in memory
//   pgdvio_example DATASET [CONFIG.yaml] [--mode M] [--max-ate METRES] a folder or a bag
//
// Prints a pose now and then, the plane map, the health, and the ATE against the ground truth;
// exits 1 when --max-ate is given and exceeded, 2 on bad input.
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "pgdvio/core/error.hpp"
#include "pgdvio/evaluation.hpp"
#include "pgdvio/odometry.hpp"
#include "pgdvio/recording.hpp"
#include "pgdvio/simulation.hpp"
#include "pgdvio/version.hpp"

namespace {

struct Args {
  std::string input, second, mode = "planes";
  double max_ate = -1.0;
};

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--mode" && i + 1 < argc) a.mode = argv[++i];
    else if (arg == "--max-ate" && i + 1 < argc) a.max_ate = std::atof(argv[++i]);
    else if (a.input.empty()) a.input = arg;
    else a.second = arg;
  }
  if (a.input.empty()) throw pgdvio::InputError("usage: pgdvio_example SCENE.yaml SECONDS | DATASET [CONFIG]");
  return a;
}

/// The loop a program with its own sensors writes: every reading goes in as it arrives.
pgdvio::Trajectory feed(pgdvio::DatasetSource& source, pgdvio::Odometry& odo) {
  pgdvio::Trajectory estimate;
  while (std::optional<pgdvio::SensorEvent> event = source.next()) {
    std::vector<pgdvio::PoseEstimate> poses;
    if (const auto* imu = std::get_if<pgdvio::ImuSample>(&*event))
      poses = odo.add_imu(*imu);  // t (ns), gyro (rad/s), accel (m/s²) in {I}
    else
      poses = odo.add_frame(std::get<pgdvio::RgbdFrame>(*event));  // BGR + depth in metres
    for (const pgdvio::PoseEstimate& p : poses) {
      const pgdvio::PoseRow row = pgdvio::pose_row(p, pgdvio::PoseFrame::kCamera);
      if (estimate.size() % 50 == 0)
        std::printf("t %.3f s  camera at (%.3f, %.3f, %.3f) m\n", pgdvio::ns_to_seconds(row.t), row.p_BinW.x(),
                    row.p_BinW.y(), row.p_BinW.z());
      estimate.push_back(row.t, row.p_BinW, row.q_BtoW);
    }
  }
  return estimate;
}

int run(const Args& a) {
  std::unique_ptr<pgdvio::SimulatedRecording> sim;
  pgdvio::Recording rec;
  pgdvio::Trajectory truth;
  pgdvio::DatasetSource* source = nullptr;
  pgdvio::EstimatorOptions options;
  if (ends_with(a.input, ".yaml")) {
    pgdvio::sim::SimulationOverrides o;
    o.duration = a.second.empty() ? 5.0 : std::atof(a.second.c_str());
    o.width = 320, o.height = 240;
    sim = std::make_unique<pgdvio::SimulatedRecording>(a.input, o);
    source = &sim->source();
    truth = sim->ground_truth();
    options = pgdvio::make_estimator_options({.mode = a.mode});
  } else {
    rec = pgdvio::open_recording(a.input, a.second, a.mode);
    source = rec.source.get();
    if (rec.ground_truth) truth = pgdvio::read_trajectory(*rec.ground_truth);
    options = rec.options;
  }
  pgdvio::Odometry odo(source->calibration(), options);
  const pgdvio::Trajectory estimate = feed(*source, odo);
  if (!odo.initialized()) throw pgdvio::InputError("the filter never started: " + odo.init_status());

  std::printf("libpgdvio %s, mode %s: %zu poses from %ld frames\n", pgdvio::library_version(),
              odo.options().mode.c_str(), estimate.size(), odo.stats().frames);
  const std::vector<pgdvio::MapPlane> planes = odo.plane_map();
  std::printf("plane map: %zu planes\n", planes.size());
  for (std::size_t i = 0; i < planes.size() && i < 5; ++i)
    std::printf("  plane %ld: n (%.3f, %.3f, %.3f), d %.3f m, %.2f m^2 seen\n", planes[i].id, planes[i].n.x(),
                planes[i].n.y(), planes[i].n.z(), planes[i].d, planes[i].area);
  const pgdvio::HealthStats& h = odo.health();
  std::printf("health: %ld of %ld frames with a visual update, longest IMU-only stretch %.2f s\n",
              h.frames_with_visual_update, odo.stats().frames_processed, h.imu_only_longest_s);
  if (truth.empty()) return 0;
  const pgdvio::TrajectoryEvalOutcome ate = pgdvio::evaluate_trajectory(truth, estimate, {});
  if (!ate.result) throw pgdvio::InputError("evaluation: " + ate.failure);
  std::printf("ATE RMSE %.4f m over %zu poses (se3 alignment)\n", ate.result->translation.rmse, ate.result->pairs);
  return a.max_ate >= 0 && ate.result->translation.rmse > a.max_ate ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse(argc, argv));
  } catch (const pgdvio::InputError& e) {
    std::fprintf(stderr, "pgdvio_example: %s\n", e.what());
    return 2;
  }
}
