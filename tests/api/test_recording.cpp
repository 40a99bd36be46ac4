// The file side of the library (pgdvio/recording.hpp, pgdvio/evaluation.hpp) against the command
// line: running a recording through the API gives `pgdvio run`'s trajectory.tum exactly, and
// evaluating the files gives the numbers `pgdvio eval --json` prints.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "io/test_util.hpp"
#include "pgdvio/core/error.hpp"
#include "pgdvio/evaluation.hpp"
#include "pgdvio/recording.hpp"
#include "pgdvio/sim/scene.hpp"
#include "pgdvio/sim/writer.hpp"

namespace pgdvio {
namespace {

/// 4 s of the office scene at 320x240, written as `pgdvio simulate` writes it.
const std::string& office_folder() {
  static TempDir dir;
  static const std::string path = [] {
    sim::SimulationOverrides o;
    o.duration = 4.0;
    o.width = 320;
    o.height = 240;
    const sim::Simulation s(sim::load_scene(std::string(PGDVIO_SOURCE_DIR) + "/scenes/office.yaml"), o);
    const std::string p = dir.path() + "/office";
    sim::write_cid_sims(s, p);
    return p;
  }();
  return path;
}

TEST(Recording, RunGivesTheCommandLinesTrajectory) {
  const std::string config = std::string(PGDVIO_SOURCE_DIR) + "/config/sim.yaml";
  Recording rec = open_recording(office_folder(), config, "points");
  EXPECT_EQ(rec.kind, DatasetKind::kCidSims);
  EXPECT_EQ(rec.ground_truth_frame, PoseFrame::kCamera);
  ASSERT_TRUE(rec.ground_truth.has_value());
  const RecordingRun run = run_recording(rec);
  ASSERT_TRUE(run.initialized) << run.init_status;
  ASSERT_GT(run.poses.size(), 90u);

  TempDir out;
  ASSERT_EQ(run_pgdvio("run --dataset " + office_folder() + " --config " + config + " --mode points --quiet --out " +
                       out.path() + "/run"),
            0);
  const Trajectory cli = read_tum_trajectory(out.path() + "/run/trajectory.tum");
  ASSERT_EQ(cli.size(), run.poses.size());
  for (std::size_t i = 0; i < cli.size(); ++i) {
    EXPECT_EQ(cli.stamps[i], run.poses[i].t);
    EXPECT_EQ(cli.p_BinW[i], run.poses[i].p_BinW);  // shortest round-trip text: exact
    // The reader normalizes the quaternion it reads once more: equal to the last bits.
    EXPECT_LT((cli.q_BtoW[i].coeffs() - run.poses[i].q_BtoW.coeffs()).cwiseAbs().maxCoeff(), 1e-15);
  }

  const TrajectoryEvalResult ate = evaluate_trajectory_files(*rec.ground_truth, out.path() + "/run/trajectory.tum");
  ASSERT_EQ(run_pgdvio("eval --json --gt " + *rec.ground_truth + " --est " + out.path() + "/run/trajectory.tum",
                       out.path() + "/eval.json"),
            0);
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(out.path() + "/eval.json"));
  EXPECT_EQ(j["rmse"].get<double>(), ate.translation.rmse);
  EXPECT_EQ(j["pairs"].get<std::size_t>(), ate.pairs);
  EXPECT_EQ(j["rpe"]["translation"]["rmse"].get<double>(), ate.rpe_translation.rmse);
  std::printf("4 s office, points: %zu poses, ATE RMSE %.4f m\n", run.poses.size(), ate.translation.rmse);
}

/// summary.json without what depends on the machine's speed (wall time, stage timings).
nlohmann::json without_timings(nlohmann::json j) {
  j.erase("wall_time_s");
  j.erase("real_time_factor");
  j.erase("timings_ms");
  j["health"]["covariance_checks"].erase("cpu_ms_total");
  return j;
}

// The library's run_summary is the record `pgdvio run` writes: the same keys and the same numbers
// (the command line adds only its input checks' section), in planes mode so the plane counters are
// covered too.
TEST(RunSummary, EqualsTheCommandLinesSummaryJson) {
  const std::string config = std::string(PGDVIO_SOURCE_DIR) + "/config/sim.yaml";
  Recording rec = open_recording(office_folder(), config, "planes");
  const RecordingRun run = run_recording(rec);
  ASSERT_TRUE(run.initialized) << run.init_status;

  TempDir out;
  ASSERT_EQ(run_pgdvio("run --dataset " + office_folder() + " --config " + config + " --mode planes --quiet --out " +
                       out.path() + "/run"),
            0);
  nlohmann::json cli = nlohmann::json::parse(std::ifstream(out.path() + "/run/summary.json"));
  ASSERT_TRUE(cli.contains("input"));
  EXPECT_FALSE(run.summary.contains("input"));
  cli.erase("input");
  EXPECT_GT(run.summary["landmarks"]["plane_updates"].get<long>(), 0);
  EXPECT_EQ(run.summary["poses"].get<long>(), static_cast<long>(run.poses.size()));
  EXPECT_GT(run.summary["data_duration_s"].get<double>(), 3.5);
  EXPECT_EQ(without_timings(cli), without_timings(run.summary)) << without_timings(cli).dump(1) << "\n"
                                                               << without_timings(run.summary).dump(1);
}

TEST(Recording, BadPathsAndConfigsAreInputErrors) {
  EXPECT_THROW(open_recording("/nonexistent/folder"), InputError);
  TempDir dir;
  const std::string bad = dir.file("bad.yaml", "estimator:\n  no_such_key: 1\n");
  EXPECT_THROW(open_recording(office_folder(), bad), InputError);
  EXPECT_THROW(open_recording(office_folder(), "", "bogus"), InputError);
  EXPECT_THROW(evaluate_trajectory_files("/nonexistent/gt.txt", "/nonexistent/est.txt"), InputError);
}

}  // namespace
}  // namespace pgdvio
