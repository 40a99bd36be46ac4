// The whole estimator on rendered RGB-D + IMU from the simulator (office scene, reduced
// resolution, the still start and the first metres of the drive): it initializes statically,
// tracks, updates, stays close to the ground truth, and gives bit-identical output for the same
// input.
#include <gtest/gtest.h>

#include <filesystem>

#include "pgdvio/estimator/estimator.hpp"
#include "pgdvio/sim/simulation.hpp"
#include "pgdvio/sim/source.hpp"

namespace pgdvio {
namespace {

struct Recorded {
  std::vector<SensorEvent> events;
  SensorCalibration calib;
  std::vector<std::pair<Timestamp, Vec3>> truth_p_CinG;  // camera stamp -> true camera position
};

const Recorded& office_start() {
  static const Recorded rec = [] {
    Recorded r;
    sim::SimulationOverrides o;
    o.duration = 6.0;
    o.width = 320;
    o.height = 240;
    const sim::Simulation simulation(sim::load_scene(std::string(PGDVIO_SOURCE_DIR) + "/scenes/office.yaml"), o);
    sim::SimulatedSource source(simulation);
    r.calib = source.calibration();
    while (auto e = source.next()) r.events.push_back(std::move(*e));
    for (std::size_t k = 0; k < simulation.frame_count(); ++k)
      r.truth_p_CinG.emplace_back(simulation.frame_stamp(k), simulation.camera_at_frame(k).p_CinG);
    return r;
  }();
  return rec;
}

std::vector<PoseEstimate> run(const Recorded& rec, const std::string& mode, EstimatorStats* stats) {
  EstimatorOptions opt;
  opt.mode = mode;
  Estimator est(opt, rec.calib);
  std::vector<PoseEstimate> out;
  for (const SensorEvent& e : rec.events)
    for (const PoseEstimate& p : est.process(e)) out.push_back(p);
  if (stats) *stats = est.stats();
  return out;
}

TEST(EstimatorSim, TracksTheStartOfTheOfficeDrive) {
  const Recorded& rec = office_start();
  EstimatorStats stats;
  const auto poses = run(rec, "points", &stats);
  ASSERT_GT(poses.size(), 100u);
  EXPECT_GT(stats.points_msckf + stats.slam_updates, 1000);
  // Depth reaches the filter. At this reduced resolution the tracker's depth-edge check rejects
  // most look-ups (24915 observations: 1722 valid, 16905 discontinuous, 6288 missing), so this
  // asserts use, not a share; the share at full resolution is in the run summaries.
  EXPECT_GT(stats.depth_valid, 1000);
  // {G} of the simulator starts at the first camera; ours at the IMU under gravity with yaw 0:
  // compare displacements since the first pose, whose lengths do not depend on yaw.
  std::map<Timestamp, Vec3> truth(rec.truth_p_CinG.begin(), rec.truth_p_CinG.end());
  const Vec3 e0 = poses.front().p_CinG, g0 = truth.at(poses.front().t);
  double path = 0.0, worst = 0.0;
  Vec3 prev = g0;
  for (const PoseEstimate& p : poses) {
    const Vec3 g = truth.at(p.t);
    path += (g - prev).norm();
    prev = g;
    worst = std::max(worst, std::abs((p.p_CinG - e0).norm() - (g - g0).norm()));
  }
  std::printf("observations %ld: depth valid %ld, missing %ld, out of range %ld, discontinuous %ld\n",
              stats.observations, stats.depth_valid, stats.depth_missing, stats.depth_out_of_range,
              stats.depth_discontinuous);
  std::printf("office start: %zu poses, %.2f m driven, worst displacement error %.3f m\n",
              poses.size(), path, worst);
  EXPECT_GT(path, 1.0);
  EXPECT_LT(worst, 0.05 * path + 0.02);
}

TEST(EstimatorSim, SameInputSameOutput) {
  const Recorded& rec = office_start();
  const auto a = run(rec, "points", nullptr), b = run(rec, "points", nullptr);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].t, b[i].t);
    EXPECT_EQ(a[i].p_IinG, b[i].p_IinG);
    EXPECT_EQ(a[i].R_GtoI, b[i].R_GtoI);
  }
}

}  // namespace
}  // namespace pgdvio

namespace pgdvio {
namespace {

// The high-rate output: the last updated state carried (mean only) to the newest IMU reading,
// a few milliseconds past the last frame and close to its pose.
TEST(EstimatorSim, FastPoseReachesTheNewestImuReading) {
  const Recorded& rec = office_start();
  Estimator est(EstimatorOptions{}, rec.calib);
  EXPECT_FALSE(est.fast_pose().has_value());
  std::optional<PoseEstimate> last;
  Timestamp newest_imu = 0;
  for (const SensorEvent& e : rec.events) {
    if (const auto* s = std::get_if<ImuSample>(&e)) newest_imu = s->t;
    for (const PoseEstimate& p : est.process(e)) last = p;
  }
  ASSERT_TRUE(last.has_value());
  const auto fast = est.fast_pose();
  ASSERT_TRUE(fast.has_value());
  EXPECT_EQ(fast->t, newest_imu);
  EXPECT_GE(fast->t, est.state()->imu().t);
  const double dt = ns_to_seconds(fast->t - est.state()->imu().t);
  EXPECT_LT((fast->p_IinG - last->p_IinG).norm(), 1.0 * dt + 0.01);  // speed < 1 m/s
}

}  // namespace
}  // namespace pgdvio
