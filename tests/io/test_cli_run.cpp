// Runs the built `pgdvio simulate` and `pgdvio run` end to end on a short office drive:
// trajectory.tum and summary.json agree, the same input gives byte-identical output, and the
// --state-log file holds one row per pose whose gyroscope-bias estimate agrees with the
// simulator's true bias within its own uncertainty. `--mode planes` keeps plane landmarks;
// `--mode full` adds drift suppression and its summary; an unknown mode is refused (exit code 2).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "test_util.hpp"

namespace pgdvio {
namespace {

std::string read_text(const std::string& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}

/// The numeric rows of a whitespace-separated text file ('#' lines skipped).
std::vector<std::vector<double>> read_rows(const std::string& p) {
  std::vector<std::vector<double>> rows;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    std::vector<double> r;
    for (double v; ss >> v;) r.push_back(v);
    rows.push_back(r);
  }
  return rows;
}

// The SLAM bias test (estimator.points.slam_bias_window) is off by default and drops nothing;
// on, it drops the SLAM points of this rendered drive whose innovations have a mean (office, 8 s,
// 320x240: 0 by default; with a 5-update window some, see summary.json's landmarks.slam_biased).
TEST(CliRun, SlamBiasTestIsCountedInTheSummary) {
  const TempDir tmp;
  const std::string seq = tmp.path() + "/seq", config = tmp.path() + "/bias.yaml";
  ASSERT_EQ(run_pgdvio("simulate --scene " + std::string(PGDVIO_SOURCE_DIR) +
                       "/scenes/office.yaml --duration 8 --width 320 --height 240 --out " + seq),
            0);
  {
    std::ofstream f(config);
    f << "dataset:\n  format: cid_sims\nestimator:\n  points:\n    slam_bias_window: 5\n";
  }
  ASSERT_EQ(run_pgdvio("run --quiet --dataset " + seq + " --out " + tmp.path() + "/off"), 0);
  ASSERT_EQ(run_pgdvio("run --quiet --dataset " + seq + " --config " + config + " --out " + tmp.path() + "/on"), 0);
  const auto off = nlohmann::json::parse(read_text(tmp.path() + "/off/summary.json"));
  const auto on = nlohmann::json::parse(read_text(tmp.path() + "/on/summary.json"));
  EXPECT_EQ(off["landmarks"]["slam_biased"].get<long>(), 0) << off["landmarks"].dump();
  EXPECT_GT(on["landmarks"]["slam_biased"].get<long>(), 0) << on["landmarks"].dump();
}

TEST(CliRun, SimulatedOfficeDriveEndToEnd) {
  const TempDir tmp;
  const std::string seq = tmp.path() + "/seq";
  ASSERT_EQ(run_pgdvio("simulate --scene " + std::string(PGDVIO_SOURCE_DIR) +
                       "/scenes/office.yaml --duration 8 --width 320 --height 240 --out " + seq),
            0);
  for (const char* out : {"/a", "/b"})
    ASSERT_EQ(run_pgdvio("run --quiet --state-log --dataset " + seq + " --out " + tmp.path() + out), 0);
  ASSERT_EQ(run_pgdvio("run --quiet --mode planes --dataset " + seq + " --out " + tmp.path() + "/p"), 0);
  const auto planes = nlohmann::json::parse(read_text(tmp.path() + "/p/summary.json"));
  EXPECT_EQ(planes["mode"], "planes");
  EXPECT_GT(planes["landmarks"]["planes_final"].get<int>(), 2);
  EXPECT_GT(planes["landmarks"]["plane_updates"].get<int>(), 100);
  EXPECT_EQ(planes["poses"].get<std::size_t>(), read_rows(tmp.path() + "/p/trajectory.tum").size());
  // The plane map: every landmark, with an outline on its plane; the PLY has one face per outline.
  const auto map = nlohmann::json::parse(read_text(tmp.path() + "/p/planes.json"));
  ASSERT_GE(map["planes"].size(), planes["landmarks"]["planes_final"].get<std::size_t>());
  int outlines = 0;
  for (const auto& p : map["planes"]) {
    const Eigen::Vector3d n(p["n"][0], p["n"][1], p["n"][2]);
    EXPECT_NEAR(n.norm(), 1.0, 1e-9);
    if (p["outline"].size() < 3) continue;
    ++outlines;
    for (const auto& x : p["outline"])
      EXPECT_NEAR(n.dot(Eigen::Vector3d(x[0], x[1], x[2])), p["d"].get<double>(), 1e-6);
  }
  EXPECT_GT(outlines, 2);
  const std::string ply = read_text(tmp.path() + "/p/planes.ply");
  EXPECT_EQ(ply.rfind("ply\nformat ascii 1.0\n", 0), 0u);
  EXPECT_NE(ply.find("element face " + std::to_string(outlines) + "\n"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(tmp.path() + "/a/planes.json"));  // points mode: none
  // Full mode: planes mode plus drift suppression, with its detections and checks in the summary.
  ASSERT_EQ(run_pgdvio("run --quiet --mode full --dataset " + seq + " --out " + tmp.path() + "/f"), 0);
  const auto full = nlohmann::json::parse(read_text(tmp.path() + "/f/summary.json"));
  EXPECT_EQ(full["mode"], "full");
  ASSERT_TRUE(full.contains("drift"));
  const auto& drift = full["drift"];
  ASSERT_TRUE(drift["detections"].is_array());
  for (const char* k : {"too_few_local", "no_candidates", "matcher_empty", "overlap", "binary"})
    EXPECT_TRUE(drift["checks_rejected"].contains(k)) << k;
  for (const char* k : {"mean", "p50", "p99"}) EXPECT_TRUE(drift["ms"].contains(k)) << k;
  EXPECT_TRUE(full["timings_ms"].contains("drift"));
  EXPECT_FALSE(planes.contains("drift"));
  for (const auto& d : drift["detections"]) {
    EXPECT_GE(d["pairs"].size(), 1u);
    EXPECT_GE(d["correction"]["translation_m"].get<double>(), 0.0);
  }
  // Without a detection the drift stage leaves the filter alone: the trajectory is planes mode's.
  if (drift["detections"].empty()) {
    EXPECT_EQ(read_text(tmp.path() + "/f/trajectory.tum"), read_text(tmp.path() + "/p/trajectory.tum"));
  }
  EXPECT_EQ(run_pgdvio("run --quiet --mode everything --dataset " + seq + " --out " + tmp.path() + "/x"), 2);
  EXPECT_FALSE(std::filesystem::exists(tmp.path() + "/x/trajectory.tum"));
  const std::string traj = read_text(tmp.path() + "/a/trajectory.tum");
  EXPECT_EQ(traj, read_text(tmp.path() + "/b/trajectory.tum"));  // deterministic
  EXPECT_EQ(read_text(tmp.path() + "/a/state.txt"), read_text(tmp.path() + "/b/state.txt"));

  const auto summary = nlohmann::json::parse(read_text(tmp.path() + "/a/summary.json"));
  const auto poses = read_rows(tmp.path() + "/a/trajectory.tum");
  const auto states = read_rows(tmp.path() + "/a/state.txt");
  EXPECT_EQ(summary["poses"].get<std::size_t>(), poses.size());
  ASSERT_EQ(states.size(), poses.size());
  EXPECT_GT(poses.size(), 150u);
  const std::string header = read_text(tmp.path() + "/a/state.txt").substr(0, 200);
  EXPECT_EQ(header.rfind("# t_imu px py pz qx qy qz qw vx vy vz bgx bgy bgz bax bay baz", 0), 0u);
  for (const auto& r : states) ASSERT_EQ(r.size(), 42u);

  // The last row's gyroscope bias against the truth at that time (imu_state_gt.txt: t p q v bg ba),
  // within 4 of the row's own σ per axis.
  const auto gt = read_rows(seq + "/imu_state_gt.txt");
  const auto& last = states.back();
  const std::vector<double>* truth = nullptr;
  for (const auto& g : gt)
    if (std::abs(g[0] - last[0]) < 0.0026) truth = &g;
  ASSERT_NE(truth, nullptr);
  for (int i = 0; i < 3; ++i) {
    const double err = last[11 + i] - (*truth)[11 + i], sigma = last[35 + i];
    std::printf("gyro bias axis %d: error %.2e rad/s, sigma %.2e\n", i, err, sigma);
    EXPECT_GT(sigma, 0.0);
    EXPECT_LT(std::abs(err), 4.0 * sigma) << "gyro bias axis " << i;
  }
}

}  // namespace
}  // namespace pgdvio
