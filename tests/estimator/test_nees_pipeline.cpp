// Consistency of the real point pipeline: the State, the Propagator and the PointUpdater (MSCKF +
// SLAM, depth-fused triangulation, default promotion policy) on the simulator's feature-level
// measurements of the office scene (noisy IMU, pixels and depth). 20 seeds, 5 s each: the filter
// starts at 2.5 s, half a second before the drive, and the NEES is averaged from 3.5 s on.
//
// Monte-Carlo procedure: each run draws its initial error from the prior it gives the filter
// (seeded), so the error and the covariance agree from the start, also in the directions no
// measurement reaches (yaw, position). The filter's noise is the simulator's: pixel σ 0.5 px
// (FeatureOptions::pixel_sigma), IMU densities from the true calibration, and the depth model
// σ = a + b z² fitted to the simulator's axial noise 0.0012 + 0.0019 (z − 0.4)² m (Nguyen 2012,
// sim/depth_noise.hpp; up to 40% above it at 1 m, within 4% from 4 to 6 m), the grazing-angle
// term and the 1 mm quantization left out. The defaults stay tuned for real sensors.
//
// The target is an average NEES of position and orientation in [1.5, 6] (3 is ideal). Measured
// here: position 3.40, orientation 2.40 (3.85 / 2.33 with latest-estimate Jacobians; 5.29 / 2.79
// with first-estimate clones but MSCKF points triangulated from the current poses). Without the
// promotion check (slam_max_relative_sigma 0), measured before first-estimate Jacobians, tracks
// seen without depth and parallax while standing still became SLAM points linearized far from
// their true place: position 4.59, orientation 57.4.
//
// The mono filter (no depth anywhere) on the corridor-loop, a long drive at constant velocity
// where the scale rests on parallax alone, is held to the same bounds (2 seeds, 30 s): measured
// 3.06 / 3.48, with latest-estimate Jacobians as the estimator uses in mono (with first-estimate
// ones: 13.8 / 3.09). With the 5% promotion bound of the depth modes instead of mono's 1%, the
// points' depth errors fed it spurious scale information: 23.2 / 15.8.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>
#include <string>

#include "pgdvio/estimator/estimator_options.hpp"
#include "pgdvio/imu/propagator.hpp"
#include "pgdvio/points/point_updater.hpp"
#include "pgdvio/sim/features.hpp"
#include "pgdvio/sim/simulation.hpp"
#include "pgdvio/state/state.hpp"
#include "sim_observations.hpp"
#include "sim_truth.hpp"

namespace pgdvio {
namespace {

struct Nees {
  double pos = 0.0, ori = 0.0;
  int n = 0;
};

struct Run {
  std::string scene;  ///< file under scenes/
  double duration = 5.0;  ///< s of simulated data
  bool mono = false;      ///< no depth in the measurements nor the triangulation
};

// The simulator's measurement noise (header comment); everything else is the default.
PointUpdaterOptions filter_options(bool mono) {
  PointUpdaterOptions u;
  u.triangulation.use_depth = !mono;
  u.pixel_sigma = sim::FeatureOptions{}.pixel_sigma;
  u.triangulation.pixel_sigma = u.pixel_sigma;
  u.triangulation.depth_sigma_base = 0.001;
  u.triangulation.depth_sigma_quadratic = 0.0016;
  return u;
}

Nees run_seed(const Run& run, std::int64_t seed) {
  sim::SimulationOverrides o;
  o.seed = seed;
  o.duration = run.duration;
  const sim::Simulation simulation(
      sim::load_scene(std::string(PGDVIO_SOURCE_DIR) + "/scenes/" + run.scene), o);
  const sim::FeatureSimulator feats(simulation);
  const SensorCalibration& calib = simulation.true_calibration();
  StateOptions sopt;
  sopt.estimate_extrinsics = sopt.estimate_time_offset = sopt.estimate_intrinsics = false;
  // First-estimate Jacobians as the estimator uses them in each mode.
  const EstimatorOptions defaults;
  sopt.first_estimate_jacobians = run.mono ? defaults.mono_first_estimate_jacobians
                                           : defaults.state.first_estimate_jacobians;
  State state(sopt, calib);
  Propagator prop(calib.imu, calib.gravity);
  for (const ImuSample& s : simulation.imu()) prop.feed(s);
  const PointUpdaterOptions uopt = filter_options(run.mono);
  PointUpdater updater{uopt};
  const int max_clones = 11;
  const double t_start = 2.5;  // s; the drive starts at 3 s
  Nees out;
  bool started = false;
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed) * 7919u + 1u);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (std::size_t k = 0; k < feats.frame_count(); ++k) {
    const sim::FeatureFrame f = feats.frame(k);
    const sim::ImuStateGt& gt = f.imu_state;
    if (!started) {
      if (ns_to_seconds(f.t_capture) < t_start) continue;
      ImuState x0 = testing::true_imu_state(simulation, f.t_capture);
      Vec15 sig;
      sig << Vec3::Constant(1e-3), Vec3::Constant(1e-3), Vec3::Constant(1e-2), Vec3::Constant(1e-3),
          Vec3::Constant(1e-2);
      // The initial error is a draw from the prior (header comment).
      Vec15 dx;
      for (int i = 0; i < 15; ++i) dx(i) = sig(i) * n01(rng);
      x0 = retract(x0, dx);
      state.set_imu(x0);
      state.set_imu_covariance(sig.cwiseAbs2().asDiagonal());
      started = true;
    }
    const auto p = prop.propagate(state.imu(), f.t_capture);
    EXPECT_TRUE(p.has_value());
    if (!p) return out;
    state.propagate(p->x, p->Phi, p->Q);
    state.clone(f.t);
    const FrameObservations obs = testing::observations_of(f, calib.camera, !run.mono);
    std::optional<Timestamp> leaving;
    if (static_cast<int>(state.clones().size()) > max_clones) leaving = state.oldest_clone();
    updater.update(state, obs, leaving);
    if (leaving) state.marginalize_clone(*leaving);
    ImuState truth = state.imu();
    truth.R_GtoI = gt.R_ItoG.transpose();
    truth.p_IinG = gt.p_IinG;
    const Vec15 e = local(state.imu(), truth);
    const MatX& P = state.covariance();
    if (ns_to_seconds(f.t_capture) < t_start + 1.0) continue;  // the first second: prior-dominated
    const Vec3 eo = e.segment<3>(0), ep = e.segment<3>(3);
    out.ori += eo.dot(P.block<3, 3>(0, 0).ldlt().solve(eo));
    out.pos += ep.dot(P.block<3, 3>(3, 3).ldlt().solve(ep));
    ++out.n;
  }
  return out;
}

Nees average(const Run& run, int seeds) {
  Nees sum;
  for (int s = 0; s < seeds; ++s) {
    const Nees r = run_seed(run, 100 + s);
    EXPECT_GT(r.n, 0);
    sum.pos += r.pos;
    sum.ori += r.ori;
    sum.n += r.n;
  }
  if (sum.n > 0) {
    sum.pos /= sum.n;
    sum.ori /= sum.n;
  }
  std::printf("%s %s features, %d seeds, %.0f s, %d samples: NEES position %.3f, orientation %.3f\n",
              run.mono ? "mono" : "depth", run.scene.c_str(), seeds, run.duration, sum.n, sum.pos,
              sum.ori);
  return sum;
}

/// Average NEES of position and of orientation each in [1.5, 6] (3 is ideal).
void expect_consistent(const Nees& r) {
  EXPECT_GE(r.pos, 1.5);
  EXPECT_LE(r.pos, 6.0);
  EXPECT_GE(r.ori, 1.5);
  EXPECT_LE(r.ori, 6.0);
}

TEST(PipelineConsistency, AverageNeesOverTwentySeeds) {
  expect_consistent(average({"office.yaml", 5.0, false}, 20));
}

TEST(PipelineConsistency, MonoKeepsItsScaleOnALongConstantVelocityDrive) {
  expect_consistent(average({"corridor-loop.yaml", 30.0, true}, 2));
}

}  // namespace
}  // namespace pgdvio
