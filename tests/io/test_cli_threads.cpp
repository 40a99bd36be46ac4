// `pgdvio run` decodes ahead on a reader thread by default; `--threads 1` reads and decodes on
// the estimator's thread. Both must write byte-identical trajectory.tum, planes.json and
// summary.json (timings aside), on a simulated drive and on the real TUM fr1/rpy fixture.
// `--profile` adds its table to summary.json and changes nothing else. With the reader thread the
// work on each frame's images alone is also done there, ahead (FramePreparer): the same output.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "test_util.hpp"

namespace pgdvio {
namespace {

namespace fs = std::filesystem;

std::string read_text(const std::string& p) {
  std::ifstream in(p);
  EXPECT_TRUE(in.good()) << p;
  return {std::istreambuf_iterator<char>(in), {}};
}

/// summary.json without what measures time: wall time, real-time factor, stage timings, the
/// drift stage's ms, the covariance checks' CPU time and --profile's table.
nlohmann::json summary_without_timings(const std::string& run_dir) {
  nlohmann::json j = nlohmann::json::parse(read_text(run_dir + "/summary.json"));
  for (const char* k : {"wall_time_s", "real_time_factor", "timings_ms", "profile"}) j.erase(k);
  if (j.contains("drift")) j["drift"].erase("ms");
  if (j.contains("health") && j["health"].contains("covariance_checks"))
    j["health"]["covariance_checks"].erase("cpu_ms_total");
  return j;
}

/// Runs `args` with --threads 1 and 2 into DIR/<name>_t<N> and checks the outputs agree (any
/// count above 1 takes the same path: one reader thread).
void expect_identical_runs(const std::string& dir, const std::string& name, const std::string& args) {
  const std::string one = dir + "/" + name + "_t1";
  ASSERT_EQ(run_pgdvio("run --quiet --threads 1 " + args + " --out " + one), 0) << args;
  for (const std::string threads : {"2"}) {
    const std::string many = dir + "/" + name + "_t" + threads;
    // --profile on the threaded runs: it must not change the output either.
    ASSERT_EQ(run_pgdvio("run --quiet --profile --threads " + threads + " " + args + " --out " + many), 0);
    const std::string traj = read_text(one + "/trajectory.tum");
    EXPECT_GT(traj.size(), 1000u);
    EXPECT_EQ(traj, read_text(many + "/trajectory.tum")) << name << ", threads " << threads;
    const nlohmann::json s1 = summary_without_timings(one), sn = summary_without_timings(many);
    EXPECT_EQ(s1, sn) << name << ", threads " << threads << ":\n" << nlohmann::json::diff(s1, sn).dump(1);
    if (fs::exists(one + "/planes.json")) {
      EXPECT_EQ(read_text(one + "/planes.json"), read_text(many + "/planes.json")) << name;
    }
    const auto profile = nlohmann::json::parse(read_text(many + "/summary.json"))["profile"];
    EXPECT_EQ(profile["frames"].get<long>(), s1["frames"].get<long>());
    // Every frame was prepared once (grey, pyramid, corners, planes; frame_preparer.hpp): on
    // the reader thread, or by the estimator itself where the reader handed it over unprepared
    // (PrefetchOptions::share_preparation), so the comparison above covers both.
    long prepared = 0;
    for (const auto& r : profile["stages"])
      if (r["stage"] == "input: frame preparation") prepared = r["calls"].get<long>();
    EXPECT_EQ(prepared + profile["frames_unprepared"].get<long>(), profile["frames"].get<long>()) << name;
    EXPECT_GE(profile["estimator_wait_share"].get<double>(), 0.0);
    EXPECT_LE(profile["estimator_wait_share"].get<double>(), 1.0);
  }
}

TEST(CliThreads, SimulatedDriveIdenticalAcrossThreadCounts) {
  const TempDir tmp;
  const std::string seq = tmp.path() + "/seq";
  ASSERT_EQ(run_pgdvio("simulate --scene " + std::string(PGDVIO_SOURCE_DIR) +
                       "/scenes/office.yaml --duration 6 --width 320 --height 240 --out " + seq),
            0);
  expect_identical_runs(tmp.path(), "points", "--dataset " + seq);
  expect_identical_runs(tmp.path(), "planes", "--mode planes --dataset " + seq);
  expect_identical_runs(tmp.path(), "full", "--mode full --dataset " + seq);
}

TEST(CliThreads, RealTumFr1RpyIdenticalAcrossThreadCounts) {
  const std::string fixture = shared_data() + "/tum_fr1_rpy_last150";
  if (!fs::exists(fixture + "/groundtruth.txt"))
    GTEST_SKIP() << "real-data fixture not found at " << fixture << " (../shared/data absent)";
  const TempDir tmp;
  // The fixture is read-only: its files plus an IMU made from its truth, in a folder of links.
  const std::string seq = tmp.path() + "/rpy";
  fs::create_directories(seq);
  for (const char* f : {"rgb", "depth", "rgb.txt", "depth.txt", "groundtruth.txt"})
    fs::create_symlink(fixture + "/" + f, seq + "/" + f);
  ASSERT_EQ(run_pgdvio("simulate-imu --trajectory " + fixture + "/groundtruth.txt --seed 5 --out " + seq + "/imu.txt"), 0);
  const std::string cfg = " --config " + std::string(PGDVIO_SOURCE_DIR) + "/config/tum_fr1.yaml";
  expect_identical_runs(tmp.path(), "points", "--dataset " + seq + cfg);
  expect_identical_runs(tmp.path(), "planes", "--mode planes --dataset " + seq + cfg);
}

}  // namespace
}  // namespace pgdvio
