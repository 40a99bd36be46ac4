// The streaming interface (pgdvio/odometry.hpp) on the simulator's office start: it gives the
// Estimator's poses bit for bit, two instances run side by side, options come from YAML text,
// bad images are InputErrors that leave the filter untouched, 16-bit depth is scaled.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "pgdvio/core/error.hpp"
#include "pgdvio/eval/trajectory_eval.hpp"
#include "pgdvio/odometry.hpp"
#include "pgdvio/simulation.hpp"

namespace pgdvio {
namespace {

struct Sequence {
  SensorCalibration calib;
  std::vector<SensorEvent> events;
  Trajectory truth;
};

/// The office scene's still start and first metres of driving, 320x240 (as tests/estimator).
const Sequence& office_start() {
  static const Sequence seq = [] {
    sim::SimulationOverrides o;
    o.duration = 6.0;
    o.width = 320;
    o.height = 240;
    SimulatedRecording rec(std::string(PGDVIO_SOURCE_DIR) + "/scenes/office.yaml", o);
    Sequence s;
    s.calib = rec.calibration();
    while (auto e = rec.source().next()) s.events.push_back(std::move(*e));
    s.truth = rec.ground_truth();
    return s;
  }();
  return seq;
}

std::vector<PoseEstimate> run(Odometry& odo, const Sequence& seq) {
  std::vector<PoseEstimate> out;
  for (const SensorEvent& e : seq.events)
    for (const PoseEstimate& p : odo.add(e)) out.push_back(p);
  return out;
}

void expect_same(const std::vector<PoseEstimate>& a, const std::vector<PoseEstimate>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].t, b[i].t);
    EXPECT_EQ(a[i].p_IinG, b[i].p_IinG);
    EXPECT_EQ(a[i].R_GtoI, b[i].R_GtoI);
    EXPECT_EQ(a[i].p_CinG, b[i].p_CinG);
  }
}

TEST(Odometry, GivesTheEstimatorsPosesAndTracksTheTruth) {
  const Sequence& seq = office_start();
  Odometry odo(seq.calib, OdometryOptions{.mode = "points"});
  const std::vector<PoseEstimate> poses = run(odo, seq);
  EstimatorOptions opts;
  opts.mode = "points";
  Estimator est(opts, seq.calib);
  std::vector<PoseEstimate> direct;
  for (const SensorEvent& e : seq.events)
    for (const PoseEstimate& p : est.process(e)) direct.push_back(p);
  expect_same(poses, direct);
  ASSERT_GT(poses.size(), 150u);
  EXPECT_TRUE(odo.initialized());
  EXPECT_EQ(odo.init_status(), "");
  EXPECT_EQ(odo.stats().frames_processed, static_cast<long>(poses.size()));

  Trajectory est_traj;
  for (const PoseEstimate& p : poses) {
    const PoseRow r = pose_row(p, PoseFrame::kCamera);
    est_traj.push_back(r.t, r.p_BinW, r.q_BtoW);
  }
  const TrajectoryEvalOutcome ate = evaluate_trajectory(seq.truth, est_traj, TrajectoryEvalOptions{});
  ASSERT_TRUE(ate.result) << ate.failure;
  EXPECT_EQ(ate.result->pairs, poses.size());
  std::printf("office start through Odometry: %zu poses, ATE RMSE %.4f m, standing still %.4f m\n", poses.size(),
              ate.result->translation.rmse, ate.result->standing_still.rmse);
  // Measured 0.0202 m, 4.6 % of standing still (0.436 m); the bounds leave room for changes
  // to the filter, not for a filter that stops tracking.
  EXPECT_LT(ate.result->translation.rmse, 0.05);
  EXPECT_LT(ate.result->translation.rmse, 0.1 * ate.result->standing_still.rmse);
}

TEST(Odometry, TwoInstancesSideBySideGiveTheSamePoses) {
  const Sequence& seq = office_start();
  Odometry a(seq.calib), b(seq.calib);
  std::vector<PoseEstimate> pa, pb;
  for (const SensorEvent& e : seq.events) {  // interleaved: no state shared between them
    for (const PoseEstimate& p : a.add(e)) pa.push_back(p);
    for (const PoseEstimate& p : b.add(e)) pb.push_back(p);
  }
  ASSERT_GT(pa.size(), 150u);
  expect_same(pa, pb);
}

TEST(Odometry, SixteenBitDepthIsScaledToMetres) {
  const Sequence& seq = office_start();
  const double scale = 5000.0;  // TUM's units
  Odometry raw(seq.calib, OdometryOptions{.depth_scale = scale}), metres(seq.calib);
  std::vector<PoseEstimate> p_raw, p_m;
  for (const SensorEvent& e : seq.events) {
    if (const auto* f = std::get_if<RgbdFrame>(&e)) {
      RgbdFrame r = *f, m = *f;
      f->depth.convertTo(r.depth, CV_16UC1, scale);  // what a sensor writes
      r.depth.convertTo(m.depth, CV_32FC1, 1.0 / scale);
      for (const PoseEstimate& p : raw.add_frame(r)) p_raw.push_back(p);
      for (const PoseEstimate& p : metres.add_frame(m)) p_m.push_back(p);
    } else {
      for (const PoseEstimate& p : raw.add(e)) p_raw.push_back(p);
      for (const PoseEstimate& p : metres.add(e)) p_m.push_back(p);
    }
  }
  ASSERT_GT(p_raw.size(), 150u);
  expect_same(p_raw, p_m);
}

TEST(Odometry, BadImagesAreInputErrorsAndChangeNothing) {
  const Sequence& seq = office_start();
  Odometry odo(seq.calib);
  const RgbdFrame* first = nullptr;
  for (const SensorEvent& e : seq.events)
    if ((first = std::get_if<RgbdFrame>(&e))) break;
  ASSERT_NE(first, nullptr);
  RgbdFrame small = *first;
  small.color = cv::Mat(10, 10, CV_8UC3, cv::Scalar::all(0));
  RgbdFrame signed_depth = *first;
  first->depth.convertTo(signed_depth.depth, CV_16SC1, 1000.0);
  RgbdFrame no_depth = *first;
  no_depth.depth = cv::Mat();
  RgbdFrame float_colour = *first;
  first->color.convertTo(float_colour.color, CV_32FC3);
  for (const RgbdFrame* bad : {&small, &signed_depth, &no_depth, &float_colour})
    EXPECT_THROW(odo.add_frame(*bad), InputError);
  EXPECT_EQ(odo.stats().frames, 0);
  ImuSample nan_gyro{.t = 1, .gyro = Eigen::Vector3d(0, std::nan(""), 0)};
  ImuSample inf_accel{.t = 2, .accel = Eigen::Vector3d(0, 0, INFINITY)};
  for (const ImuSample& bad : {nan_gyro, inf_accel}) EXPECT_THROW(odo.add_imu(bad), InputError);
  EXPECT_EQ(odo.stats().imu_samples, 0);
  // The same Odometry then runs the sequence exactly as a fresh one.
  Odometry fresh(seq.calib);
  expect_same(run(odo, seq), run(fresh, seq));
}

TEST(Odometry, OptionsComeFromConfigText) {
  const auto opts = [](const std::string& yaml, const std::string& mode = "") {
    return make_estimator_options(OdometryOptions{.mode = mode, .config_yaml = yaml});
  };
  EXPECT_EQ(opts("estimator:\n  max_clones: 7\n  mode: planes\n").max_clones, 7);
  EXPECT_EQ(opts("estimator:\n  mode: planes\n").mode, "planes");
  EXPECT_EQ(opts("estimator:\n  mode: planes\n", "full").mode, "full");
  EXPECT_EQ(opts("max_clones: 5\n").max_clones, 5);  // the estimator mapping alone
  EXPECT_EQ(opts("dataset:\n  format: tum\n").max_clones, EstimatorOptions{}.max_clones);
  EXPECT_EQ(opts("").mode, "points");
  const auto message = [&](const std::string& yaml, const std::string& mode = "") -> std::string {
    try {
      opts(yaml, mode);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(message("estimator:\n  max_clones: 7\n  no_such_key: 1\n").find("estimator.no_such_key"),
            std::string::npos);
  EXPECT_NE(message("estimator: [1, 2\n").find("YAML syntax"), std::string::npos);
  EXPECT_NE(message("", "bogus").find("bogus"), std::string::npos);
  EXPECT_NE(message("max_clones: 1\n").find("max_clones"), std::string::npos);
  // The library checks every option as `run` does, not only the mode and the window.
  EXPECT_NE(message("estimator:\n  tracker:\n    klt_window: 1\n").find("estimator.tracker.klt_window: must be at least 3"),
            std::string::npos);
  EXPECT_NE(message("points:\n  pixel_sigma: -1\n").find("estimator.points.pixel_sigma: must be > 0"),
            std::string::npos);
  EXPECT_NE(message("drift:\n  detector:\n    matcher: rrwm\n").find("estimator.drift.detector.matcher"),
            std::string::npos);
  EstimatorOptions contradicting;
  contradicting.plane_extractor.min_depth = 5.0;
  contradicting.plane_extractor.max_depth = 4.0;
  try {
    Odometry odo(office_start().calib, contradicting);
    ADD_FAILURE() << "a minimum depth above the maximum was accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "estimator.plane_extractor.min_depth: must be below estimator.plane_extractor.max_depth");
  }
  EXPECT_THROW(Odometry(office_start().calib, OdometryOptions{.depth_scale = 0.0}), InputError);
}

TEST(Odometry, PlanesModeGivesAPlaneMapAndHealth) {
  const Sequence& seq = office_start();
  Odometry odo(seq.calib, OdometryOptions{.mode = "planes"});
  const std::vector<PoseEstimate> poses = run(odo, seq);
  ASSERT_GT(poses.size(), 150u);
  const std::vector<MapPlane> map = odo.plane_map();
  ASSERT_FALSE(map.empty());
  for (const MapPlane& p : map) EXPECT_NEAR(p.n.norm(), 1.0, 1e-9);
  EXPECT_EQ(odo.stats().planes_added, static_cast<long>(map.size()));
  EXPECT_GT(odo.health().frames_with_visual_update, odo.stats().frames_processed * 9 / 10);
  ASSERT_TRUE(odo.latest_imu_state().has_value());
  EXPECT_GE(odo.latest_imu_state()->t, odo.estimator().state()->imu().t);
}

}  // namespace
}  // namespace pgdvio
