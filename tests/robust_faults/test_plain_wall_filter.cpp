// The plain-wall fault (docs/robustness.md, "What the plain wall's error is made of") without
// the image front end: the filter's own parts (the static initializer's prior, the propagation,
// the MSCKF and SLAM updates with their chi² gate) on the simulator's feature-level
// measurements of the same drive (exact data association, Gaussian pixel and depth noise, no
// landmarks on the plain surfaces). The question it answers: does the filter itself stay
// consistent through 2.6 s without any feature and a 90° turn, and through the first updates
// after it? On rendered images it does not: the accelerometer bias and the velocity jump on the
// return (velocity NEES up to 58). Here the errors stay inside the covariance, so that jump comes
// from the measurements (KLT tracks that drifted off their surface point while the turn ended),
// not from the covariance, the initial prior or the gate.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <string>
#include <vector>

#include "pgdvio/estimator/estimator_options.hpp"
#include "pgdvio/imu/propagator.hpp"
#include "pgdvio/imu/static_initializer.hpp"
#include "pgdvio/points/point_updater.hpp"
#include "pgdvio/sim/features.hpp"
#include "pgdvio/sim/simulation.hpp"
#include "pgdvio/state/state.hpp"
#include "fault_runs.hpp"
#include "plain_wall_scene.hpp"
#include "sim_observations.hpp"
#include "sim_truth.hpp"

namespace pgdvio {
namespace {

struct BlankRun {
  double blank_s = 0.0;      ///< longest time between frames with a point update after the start, s
  double t_return = 0.0;     ///< first frame with a point update after it, s since the start
  double max_nees_v = 0.0;   ///< largest NEES of the velocity (3 dof) in the 2 s after the return
  double max_nees_ba = 0.0;  ///< the same for the accelerometer bias
  double final_error = 0.0;  ///< IMU position error at the last frame, m
  double ate = 0.0;          ///< RMSE of the IMU positions after se3 alignment (as the fault tests), m
};

double nees(const Vec3& e, const MatX& P, int offset) { return e.dot(P.block<3, 3>(offset, offset).ldlt().solve(e)); }

/// `wall`: the far wall's texture, "plain" (the fault) or "noise" (the clean run).
BlankRun run_seed(std::int64_t seed, const std::string& wall = "plain") {
  sim::SimulationOverrides o;
  o.seed = seed;
  o.duration = 20.0;
  o.width = 320;
  o.height = 240;
  const sim::Simulation simulation(testing::wall_room(wall), o);
  sim::FeatureOptions fo;
  fo.plain_density = 0.0;  // a corner detector finds nothing on a uniform surface
  const sim::FeatureSimulator feats(simulation, fo);
  const SensorCalibration& calib = simulation.true_calibration();
  // The estimator's defaults, the calibration held at the truth (the features are measured
  // through the true camera model).
  const EstimatorOptions defaults;
  StateOptions sopt = defaults.state;
  sopt.estimate_extrinsics = sopt.estimate_time_offset = sopt.estimate_intrinsics = false;
  State state(sopt, calib);
  Propagator prop(calib.imu, calib.gravity);
  for (const ImuSample& s : simulation.imu()) prop.feed(s);
  const std::deque<ImuSample> buffer(simulation.imu().begin(), simulation.imu().end());
  PointUpdaterOptions uopt = defaults.points;
  uopt.triangulation.use_depth = true;
  PointUpdater updater{uopt};

  BlankRun out;
  std::vector<Vec3> est, gt;
  bool started = false;
  double last_update = -1.0;
  for (std::size_t k = 0; k < feats.frame_count(); ++k) {
    const sim::FeatureFrame f = feats.frame(k);
    const double t = ns_to_seconds(f.t_capture - simulation.t_begin());
    if (!started) {
      // The static initializer on the still start, as the estimator runs it: its tilt carries
      // the accelerometer bias, its prior is the one under test. Position and yaw (the gauge)
      // are placed at the truth.
      if (t < defaults.init.window + 0.1) continue;
      const InitAttempt a = try_static_init(buffer, f.t_capture, calib.gravity, calib.imu, defaults.init);
      EXPECT_TRUE(a.init.has_value()) << a.reason;
      if (!a.init) return out;
      ImuState x0 = a.init->x;
      const Mat3 R_diff = f.imu_state.R_ItoG * x0.R_ItoG().transpose();
      const Mat3 R_yaw = Eigen::AngleAxisd(std::atan2(R_diff(1, 0), R_diff(0, 0)), Vec3::UnitZ()).toRotationMatrix();
      x0.R_GtoI = (R_yaw * x0.R_ItoG()).transpose();
      x0.p_IinG = f.imu_state.p_IinG;
      state.set_imu(x0);
      state.set_imu_covariance(a.init->P);
      started = true;
      last_update = t;
    }
    const auto p = prop.propagate(state.imu(), f.t_capture);
    EXPECT_TRUE(p.has_value());
    if (!p) return out;
    state.propagate(p->x, p->Phi, p->Q);
    state.clone(f.t);
    std::optional<Timestamp> leaving;
    if (static_cast<int>(state.clones().size()) > defaults.max_clones) leaving = state.oldest_clone();
    const PointUpdateStats s = updater.update(state, testing::observations_of(f, calib.camera), leaving);
    if (leaving) state.marginalize_clone(*leaving);

    const ImuState truth = testing::true_imu_state(simulation, f.t_capture);
    if (s.msckf_used + s.slam_updated > 0) {
      if (t - last_update > out.blank_s) {
        out.blank_s = t - last_update;
        out.t_return = t;
        out.max_nees_v = out.max_nees_ba = 0.0;  // a longer blank: measure after that one
      }
      last_update = t;
    }
    if (out.blank_s > 0.0 && t - out.t_return <= 2.0) {
      const MatX& P = state.covariance();
      out.max_nees_v =
          std::max(out.max_nees_v, nees(truth.v_IinG - state.imu().v_IinG, P, state.imu_vel_var().offset));
      out.max_nees_ba = std::max(out.max_nees_ba, nees(truth.ba - state.imu().ba, P, state.imu_ba_var().offset));
    }
    out.final_error = (truth.p_IinG - state.imu().p_IinG).norm();
    est.push_back(state.imu().p_IinG);
    gt.push_back(truth.p_IinG);
  }
  out.ate = testing::rmse_ate(est, gt);
  return out;
}

// χ²₃ at 0.999: a consistent 3-dof error exceeds it once in a thousand frames.
constexpr double kChi2ThreeDof999 = 16.27;

TEST(PlainWallFilter, BridgesTheBlankConsistentlyOnExactTracks) {
  for (std::int64_t seed : {1, 2, 3}) {
    const BlankRun r = run_seed(seed);
    std::printf("seed %ld: no point update for %.2f s, back at %.2f s; in the 2 s after: largest NEES velocity "
                "%.1f, accelerometer bias %.1f; final position error %.4f m\n",
                static_cast<long>(seed), r.blank_s, r.t_return, r.max_nees_v, r.max_nees_ba, r.final_error);
    // The wall took every feature away, as in the rendered run (2.57 s there).
    EXPECT_GE(r.blank_s, 2.5) << "seed " << seed;
    // The first updates after it keep the velocity and the bias inside their covariance.
    EXPECT_LT(r.max_nees_v, kChi2ThreeDof999) << "seed " << seed;
    EXPECT_LT(r.max_nees_ba, kChi2ThreeDof999) << "seed " << seed;
    // And the whole 20 s end within a few centimetres (rendered, default tracker: 0.15 m on seed 1).
    EXPECT_LT(r.final_error, 0.05) << "seed " << seed;
  }
}

// What the blank itself costs, with a front end that makes no error: the same drive, the far
// wall plain or textured, on exact tracks (seeds 1-5, as the fault test's median). Measured:
// plain 0.0079 / 0.0148 / 0.0090 / 0.0043 / 0.0092 m, textured 0.0031 / 0.0025 / 0.0023 /
// 0.0030 / 0.0028 m, medians 0.0090 / 0.0028 m (3.2x). So the 2x-of-clean bound of
// Faults.DISABLED_FacingAPlainWall cannot hold in `points` mode against a clean run this good:
// 2.7-3.0 s of IMU alone and a 90 deg turn cost more than a textured run's whole error. What a
// perfect front end would leave is still below 2x the rendered clean runs (0.0093 m with the
// default tracker, 0.0062 m with the anchored one: 0.0186 / 0.0124 m). docs/robustness.md.
TEST(PlainWallFilter, AteRatioOnExactTracks) {
  std::vector<double> plain, noise;
  for (std::int64_t seed : {1, 2, 3, 4, 5}) {
    plain.push_back(run_seed(seed, "plain").ate);
    noise.push_back(run_seed(seed, "noise").ate);
    std::printf("seed %ld: ATE plain %.4f m, textured %.4f m\n", static_cast<long>(seed), plain.back(), noise.back());
  }
  std::printf("median plain %.4f m, textured %.4f m, ratio %.2f\n", testing::median(plain), testing::median(noise),
              testing::median(plain) / testing::median(noise));
  // Within 2x of the rendered clean runs (above), and more than 2x of the exact textured ones.
  EXPECT_LT(testing::median(plain), 0.0124);
  EXPECT_GT(testing::median(plain), 2.0 * testing::median(noise));
}

}  // namespace
}  // namespace pgdvio
