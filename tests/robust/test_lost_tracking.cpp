// A run in which tracking is lost, through the real `pgdvio run`: the lens is covered (black
// frames without depth) from 2 s to the end, the filter loses itself about 3 s into that and
// re-initializes, and the run ends while it waits for a usable frame. It keeps emitting the
// dead-reckoned poses and writes every output whole (docs/robustness.md, "Faults").
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "dataset_edit.hpp"

namespace pgdvio::robust {
namespace {

TEST(LostTracking, RunWritesEveryOutputThroughALossAndEndsWhileLost) {
  TempDir tmp;
  const std::string scene = tmp.file("office_covered.yaml", read_text(std::string(PGDVIO_SOURCE_DIR) + "/scenes/office.yaml") +
                                                                "\nfaults:\n  blackout_start: 2.0\n  blackout_duration: 10.0\n");
  const std::string seq = tmp.path() + "/seq", out = tmp.path() + "/out";
  const CliResult sim =
      run_cli("simulate --scene " + scene + " --duration 7 --width 160 --height 120 --out " + seq, tmp.path());
  ASSERT_EQ(sim.code, 0) << sim.err;
  const CliResult r = run_cli("run --quiet --state-log --dataset " + seq + " --out " + out, tmp.path());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("tracking lost"), std::string::npos) << r.err;

  const nlohmann::json s = nlohmann::json::parse(read_text(out + "/summary.json"));
  ASSERT_GE(s["health"]["lost_intervals"].size(), 1u) << s["health"].dump();
  EXPECT_GT(s["health"]["frames_dead_reckoned"].get<long>(), 0);
  // Ended without a state: no calibration estimate to give, no landmarks.
  EXPECT_TRUE(s["calibration_estimate"].is_null()) << s["calibration_estimate"].dump();
  EXPECT_EQ(s["landmarks"]["slam_points_final"].get<long>(), 0);

  // Every pose written, finite; state.txt has a row only for the poses the filter estimated.
  std::size_t poses = 0;
  for (const std::string& line : read_lines(out + "/trajectory.tum")) {
    if (line.empty() || line[0] == '#') continue;
    ++poses;
    for (const std::string& v : fields(line)) EXPECT_TRUE(std::isfinite(std::stod(v))) << line;
  }
  EXPECT_EQ(poses, s["poses"].get<std::size_t>());
  std::size_t states = 0;
  for (const std::string& line : read_lines(out + "/state.txt"))
    if (!line.empty() && line[0] != '#') ++states;
  EXPECT_GT(states, 0u);
  EXPECT_LT(states, poses);
}

// Not a loss: the twin-rooms drive at 320x240 (the scene's seed) used to lose its covariance's
// positive definiteness at 26.5 s in `planes` and `full` mode and re-initialize. At the end of
// the corridor, where its near walls end in front of the far room, SLAM point tracks slid from
// the wall ends onto the room behind; the estimate put those points 0.1 m in front of the camera
// and far out of the image, where the projection's Jacobian is near its singularity (10^10 px/m),
// and the gate let residuals of 2000 px through. SLAM points the estimate places out of the image
// are now marginalized (src/points/point_updater.cpp, slam_update). 27.6 s reach the old loss.
TEST(LostTracking, TwinRoomsCorridorEndKeepsTheCovariancePositiveDefinite) {
  TempDir tmp;
  const std::string seq = tmp.path() + "/seq", out = tmp.path() + "/out";
  const CliResult sim = run_cli("simulate --scene " + std::string(PGDVIO_SOURCE_DIR) +
                                    "/scenes/twin-rooms.yaml --duration 27.6 --width 320 --height 240 --out " + seq,
                                tmp.path());
  ASSERT_EQ(sim.code, 0) << sim.err;
  const CliResult r = run_cli("run --quiet --mode planes --config " + std::string(PGDVIO_SOURCE_DIR) +
                                  "/config/sim.yaml --dataset " + seq + " --out " + out,
                              tmp.path());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("tracking lost"), std::string::npos) << r.err;
  const nlohmann::json s = nlohmann::json::parse(read_text(out + "/summary.json"));
  EXPECT_TRUE(s["health"]["lost_intervals"].empty()) << s["health"].dump();
  EXPECT_EQ(s["health"]["reinitializations"].get<long>(), 0);
  for (const nlohmann::json& d : s["health"]["degradations"])
    EXPECT_EQ(d["kind"].get<std::string>().rfind("covariance", 0), std::string::npos) << d.dump();
  // The SLAM points that left the view were dropped rather than updated.
  EXPECT_GT(s["landmarks"]["slam_out_of_view"].get<long>(), 0) << s["landmarks"].dump();
}

}  // namespace
}  // namespace pgdvio::robust
