// The filter on real Kinect images: the last 5 s of TUM fr1/rpy (../shared/data, see its README),
// end to end through the built binary: an IMU made from the motion-capture truth by
// `pgdvio simulate-imu`, then `pgdvio run` with the tum_fr1 preset and defaults only, then
// `pgdvio eval`. The sequence turns fast (a median 80 deg/s) but hardly moves: standing still at
// the mean true position scores 0.040 m, so every figure is read against that.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "test_util.hpp"

namespace pgdvio {
namespace {

namespace fs = std::filesystem;

nlohmann::json read_json(const std::string& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

class RealFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    fixture_ = std::string(PGDVIO_SHARED_DATA) + "/tum_fr1_rpy_last150";
    if (!fs::exists(fixture_ + "/groundtruth.txt"))
      GTEST_SKIP() << "real-data fixture not found at " << fixture_ << " (../shared/data absent)";
    // The fixture is read-only: the sequence is its files plus our IMU, in a folder of links.
    seq_ = tmp_.path() + "/rpy";
    fs::create_directories(seq_);
    for (const char* f : {"rgb", "depth", "rgb.txt", "depth.txt", "groundtruth.txt"})
      fs::create_symlink(fixture_ + "/" + f, seq_ + "/" + f);
    ASSERT_EQ(run_pgdvio("simulate-imu --trajectory " + fixture_ + "/groundtruth.txt --seed 5 --out " + seq_ +
                         "/imu.txt"),
              0);
  }

  /// Runs a mode with the preset and defaults; returns eval's JSON, `summary` gets summary.json.
  /// `output` adds run's output options (the trajectory's frame and clock) under the name `tag`.
  /// run's messages are kept in `<mode><tag>_stderr.txt`.
  nlohmann::json run_mode(const std::string& mode, nlohmann::json& summary, const std::string& output = "",
                          const std::string& tag = "") {
    const std::string out = tmp_.path() + "/" + mode + tag;
    EXPECT_EQ(run_pgdvio("run --quiet --dataset " + seq_ + " --config " + std::string(PGDVIO_SOURCE_DIR) +
                         "/config/tum_fr1.yaml --mode " + mode + " --out " + out + " " + output,
                         "/dev/null", out + "_stderr.txt"),
              0);
    summary = read_json(out + "/summary.json");
    const std::string ev = tmp_.path() + "/" + mode + tag + "_eval.json";
    EXPECT_EQ(run_pgdvio("eval --json --gt " + fixture_ + "/groundtruth.txt --est " + out + "/trajectory.tum", ev), 0);
    return read_json(ev);
  }

  TempDir tmp_;
  std::string fixture_, seq_;
};

TEST_F(RealFixture, PointsAndPlanesOnTumFr1Rpy) {
  nlohmann::json sp, sl;
  const nlohmann::json points = run_mode("points", sp);
  const nlohmann::json planes = run_mode("planes", sl);
  const double still = points["standing_still"]["rmse"].get<double>();
  const double ate_points = points["rmse"].get<double>();
  const double ate_planes = planes["rmse"].get<double>();
  const double rot_points = points["rotation_orientation_aligned_deg"]["rmse"].get<double>();
  const double share = sp["health"]["visual_update_share"].get<double>();
  std::printf("fr1/rpy last 5 s: standing still %.4f m; points ATE %.4f m, rotation %.2f deg, visual updates "
              "on %.1f %% of frames (pixel sigma %.2f px); planes ATE %.4f m\n",
              still, ate_points, rot_points, 100.0 * share,
              sp["health"]["point_noise"]["pixel_sigma_px"].get<double>(), ate_planes);
  // Over the poses after initialization (0.040 m over the whole 5 s).
  EXPECT_GT(still, 0.035);
  EXPECT_GE(share, 0.95);               // target: visual updates on at least 95 % of frames
  EXPECT_LE(ate_points, 0.02);          // target: 0.02 m, half of standing still
  EXPECT_LE(ate_points, 0.5 * still);
  EXPECT_LE(ate_planes, ate_points);    // target: planes no worse than points
  // The camera's pose carries the real 1.5 deg camera-to-mocap rotation (1.52 deg measured); the
  // 1 deg target is asserted on the IMU's pose, which the ground truth describes (next test).
  EXPECT_LE(rot_points, 2.0);
  EXPECT_EQ(sp["poses"].get<long>(), sp["frames_processed"].get<long>());
  // The moving start collects 20 frames: said once, not once per frame.
  std::ifstream err(tmp_.path() + "/points_stderr.txt");
  int collecting = 0;
  for (std::string line; std::getline(err, line);)
    collecting += line.find("collecting frames for the depth-based initializer") != std::string::npos;
  EXPECT_EQ(collecting, 1);
}

// The IMU here is made from the ground truth, so the ground truth is the IMU's pose on the IMU's
// clock: written so (`--output-frame imu --output-clock imu`), the estimate is compared with what
// the motion capture measured, without the camera-to-mocap rotation the filter estimates online
// (1.5 deg on this recording) and with each pose at its own time t + t_d (docs/real-data.md).
TEST_F(RealFixture, ImuPoseOnTheImuClock) {
  nlohmann::json sc, si;
  const nlohmann::json cam = run_mode("points", sc);
  const nlohmann::json imu = run_mode("points", si, "--output-frame imu --output-clock imu", "_imu");
  const double rot_cam = cam["rotation_orientation_aligned_deg"]["rmse"].get<double>();
  const double rot_imu = imu["rotation_orientation_aligned_deg"]["rmse"].get<double>();
  std::printf("fr1/rpy last 5 s, points: camera pose, camera clock: ATE %.4f m, rotation %.2f deg; IMU pose, IMU "
              "clock: ATE %.4f m, rotation %.2f deg\n",
              cam["rmse"].get<double>(), rot_cam, imu["rmse"].get<double>(), rot_imu);
  EXPECT_EQ(si["output_frame"], "imu");
  EXPECT_EQ(si["output_clock"], "imu");
  EXPECT_LE(imu["rmse"].get<double>(), cam["rmse"].get<double>());
  EXPECT_LT(rot_imu, rot_cam - 0.3);  // 0.94 against 1.52 deg measured
  EXPECT_LE(rot_imu, 1.0);            // target: 1 deg after aligning the orientations
  // The stamps: the frame's, moved by the time offset the filter held; the last by the final one.
  const auto stamps = [](const std::string& file) {
    std::vector<double> t;
    std::ifstream in(file);
    for (std::string line; std::getline(in, line);)
      if (!line.empty() && line[0] != '#') t.push_back(std::stod(line.substr(0, line.find(' '))));
    return t;
  };
  const std::vector<double> tc = stamps(tmp_.path() + "/points/trajectory.tum");
  const std::vector<double> ti = stamps(tmp_.path() + "/points_imu/trajectory.tum");
  ASSERT_EQ(tc.size(), ti.size());
  ASSERT_FALSE(tc.empty());
  for (std::size_t k = 0; k < tc.size(); ++k) EXPECT_LE(std::abs(ti[k] - tc[k]), 0.02) << k;
  EXPECT_NEAR(ti.back() - tc.back(), si["calibration_estimate"]["time_offset_s"].get<double>(), 1e-5);
  // timings.txt is stamped on the trajectory's clock: each row is the newest pose of its event.
  const std::vector<double> frames = stamps(tmp_.path() + "/points_imu/timings.txt");
  ASSERT_FALSE(frames.empty());
  std::size_t k = 0;
  for (double t : frames) {
    while (k < ti.size() && ti[k] < t - 1e-6) ++k;
    ASSERT_LT(k, ti.size()) << t;
    EXPECT_NEAR(ti[k], t, 1e-6);
  }
}

}  // namespace
}  // namespace pgdvio
