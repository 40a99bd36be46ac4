// The point updates on the project's simulator (feature level): a handheld rig with the CID-SIMS
// calibration (radtan distortion, extrinsics, time offset, all three estimated online) walks
// through a room; the state is propagated with the real IMU propagator from the simulated
// readings. The updates must beat dead reckoning by a wide margin and stay consistent.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "pgdvio/core/so3.hpp"
#include "pgdvio/imu/propagator.hpp"
#include "pgdvio/points/point_updater.hpp"
#include "pgdvio/sim/features.hpp"
#include "pgdvio/sim/simulation.hpp"
#include "sim_observations.hpp"
#include "sim_truth.hpp"
#include "test_scenes.hpp"

namespace pgdvio {
namespace {

/// A state at the true IMU state of the first frame (true biases) with the prior σ `sd`.
State start_at_truth(const sim::Simulation& sim, const StateOptions& so, const Vec15& sd) {
  State state(so, sim.true_calibration());
  state.set_imu(testing::true_imu_state(sim, sim.frame_capture_time(0)));
  state.set_imu_covariance(sd.array().square().matrix().asDiagonal());
  return state;
}

struct Result {
  double rms_pos = 0.0, rms_theta = 0.0, nees_pos = 0.0, nees_theta = 0.0;
  int frames = 0, msckf = 0, slam = 0;
};

Result run(const sim::Simulation& sim, const sim::FeatureSimulator& feats, bool update,
           bool use_depth, bool depth_rows = true) {
  const SensorCalibration& calib = sim.true_calibration();
  Vec15 sd;
  sd << Vec3::Constant(1e-3), Vec3::Constant(1e-3), Vec3::Constant(1e-2), Vec3::Constant(1e-4),
      Vec3::Constant(1e-3);
  // Extrinsics and time offset online (started at their true values); first-estimate Jacobians
  // except in mono, as the estimator's defaults (estimator.mono_first_estimate_jacobians).
  StateOptions so;
  so.first_estimate_jacobians = use_depth;
  State state = start_at_truth(sim, so, sd);
  Propagator prop(calib.imu, calib.gravity);
  for (const ImuSample& s : sim.imu()) prop.feed(s);
  PointUpdaterOptions po;
  po.triangulation.use_depth = use_depth;
  po.depth_measurements = depth_rows;
  PointUpdater updater(po);
  Result out;
  // Only every third frame (10 Hz), as a window of 11 clones then spans about a second.
  for (std::size_t k = 0; k < feats.frame_count(); k += 3) {
    const sim::FeatureFrame f = feats.frame(k);
    const Timestamp t_imu = f.t + seconds_to_ns(state.time_offset());
    std::optional<Propagation> pr;
    if (k > 0) {
      pr = prop.propagate(state.imu(), t_imu);
      if (!pr) break;
      state.propagate(pr->x, pr->Phi, pr->Q);
    }
    Vec6 d_pose_d_td;
    d_pose_d_td << (pr ? pr->omega : Vec3::Zero()), state.imu().v_IinG;
    state.clone(f.t, d_pose_d_td);
    const FrameObservations obs = testing::observations_of(f, calib.camera);
    std::optional<Timestamp> leaving;
    if (state.clones().size() > 11) leaving = state.oldest_clone();
    if (update) {
      const PointUpdateStats st = updater.update(state, obs, leaving);
      out.msckf += st.msckf_used;
      out.slam += st.slam_added;
    }
    if (leaving) state.marginalize_clone(*leaving);
    const sim::ImuStateGt gt = sim.imu_state_at(t_imu);
    const Vec3 e_th = log_so3(state.imu().R_ItoG().transpose() * gt.R_ItoG);
    const Vec3 e_p = gt.p_IinG - state.imu().p_IinG;
    const Mat3 P_th = state.covariance().block<3, 3>(0, 0), P_p = state.covariance().block<3, 3>(3, 3);
    out.rms_theta += e_th.squaredNorm();
    out.rms_pos += e_p.squaredNorm();
    out.nees_theta += e_th.dot(P_th.ldlt().solve(e_th));
    out.nees_pos += e_p.dot(P_p.ldlt().solve(e_p));
    ++out.frames;
  }
  out.rms_theta = std::sqrt(out.rms_theta / out.frames);
  out.rms_pos = std::sqrt(out.rms_pos / out.frames);
  out.nees_theta /= out.frames;
  out.nees_pos /= out.frames;
  return out;
}

TEST(PointUpdaterSim, HandheldRoomWithOnlineCalibration) {
  sim::SimulationOverrides ov;
  ov.duration = 12.0;
  const sim::Simulation simulation(sim::parse_scene(testing::handheld_room_scene("points_room", 3, 0.5), "points_room.yaml"), ov);
  const sim::FeatureSimulator feats(simulation);
  const Result with = run(simulation, feats, true, true);
  const Result paper = run(simulation, feats, true, true, false);
  const Result mono = run(simulation, feats, true, false);
  const Result none = run(simulation, feats, false, true);
  auto show = [](const char* name, const Result& r) {
    std::printf("%-22s pos %.4f m  theta %.5f rad  NEES pos %.2f theta %.2f  msckf %d slam %d\n",
                name, r.rms_pos, r.rms_theta, r.nees_pos, r.nees_theta, r.msckf, r.slam);
  };
  show("points (depth rows)", with);
  show("points (paper, 2D)", paper);
  show("mono", mono);
  show("IMU only", none);
  EXPECT_GT(with.frames, 100);
  EXPECT_GT(with.msckf, 500);
  EXPECT_GT(with.slam, 50);
  // Measured on this scene: 2.9 mm, 6.4 mm (2D only), 22.9 mm (mono), 78 mm (IMU only); before
  // first-estimate Jacobians 2.9 mm and 16.9 mm (2D only).
  EXPECT_LT(with.rms_pos, 0.1 * none.rms_pos);
  EXPECT_LT(with.rms_pos, 0.5 * mono.rms_pos);
  EXPECT_LT(paper.rms_pos, 0.4 * none.rms_pos);
  EXPECT_LT(mono.rms_pos, 0.4 * none.rms_pos);
  // Not overconfident (3 is perfect for 3 dof; the updater assumes 1 px, the scene has 0.5 px).
  EXPECT_LT(with.nees_pos, 6.0);
  EXPECT_LT(with.nees_theta, 6.0);
}


// The directions no measurement can observe, at the state's linearization points: a rotation of
// everything about gravity (column 0) and a translation of everything (columns 1-3), as error-state
// columns (docs/conventions.md: R_ItoG = R̂ Exp(δθ), so a global yaw φ is δθ = R_GtoI e_z φ).
MatX unobservable_directions(const State& s) {
  const Vec3 e = Vec3::UnitZ();
  MatX N = MatX::Zero(s.dim(), 4);
  auto pose = [&](int offset, const Mat3& R_GtoI, const Vec3& p) {
    N.block<3, 1>(offset, 0) = R_GtoI * e;
    N.block<3, 1>(offset + 3, 0) = -skew(p) * e;
    N.block<3, 3>(offset + 3, 1).setIdentity();
  };
  const ImuState& x = s.imu_linearization();
  pose(s.imu_pose_var().offset, x.R_GtoI, x.p_IinG);
  N.block<3, 1>(s.imu_vel_var().offset, 0) = -skew(x.v_IinG) * e;
  for (const auto& [t, c] : s.clones()) pose(c.var.offset, c.R_GtoI_lin, c.p_IinG_lin);
  for (const auto& [id, p] : s.points()) {
    N.block<3, 1>(p.var.offset, 0) = -skew(p.p_FinG_lin) * e;
    N.block<3, 3>(p.var.offset, 1).setIdentity();
  }
  return N;
}

/// Nᵀ P⁻¹ N: what the state knows along the unobservable directions.
MatX information_along(const State& s, const MatX& N) {
  return N.transpose() * s.covariance().ldlt().solve(N);
}

// With first-estimate Jacobians an MSCKF update adds no information along the unobservable
// directions (HN = 0 at the same N the earlier propagations and updates used); evaluated at the
// latest estimates, it does. The window is filled on the handheld room, then the IMU is propagated
// once more (so the covariance is not singular from the newest clone) and every track is used.
TEST(PointUpdaterSim, FirstEstimateUpdateAddsNoInformationOnYawOrPosition) {
  sim::SimulationOverrides ov;
  ov.duration = 4.0;
  const sim::Simulation simulation(sim::parse_scene(testing::handheld_room_scene("points_room", 3, 0.5), "points_room.yaml"), ov);
  const sim::FeatureSimulator feats(simulation);
  const SensorCalibration& calib = simulation.true_calibration();
  auto information_gain = [&](bool fej) {
    StateOptions so;
    so.first_estimate_jacobians = fej;
    Vec15 sd;
    sd << Vec3::Constant(1e-2), Vec3::Constant(1e-2), Vec3::Constant(1e-2), Vec3::Constant(1e-3),
        Vec3::Constant(1e-2);
    State state = start_at_truth(simulation, so, sd);
    Propagator prop(calib.imu, calib.gravity);
    for (const ImuSample& s : simulation.imu()) prop.feed(s);
    PointUpdaterOptions po;
    po.use_slam = false;
    PointUpdater updater(po);
    Timestamp t_last = 0;
    for (std::size_t k = 0; k + 3 < feats.frame_count(); k += 3) {
      const sim::FeatureFrame f = feats.frame(k);
      const Timestamp t_imu = f.t + seconds_to_ns(state.time_offset());
      if (k > 0) {
        const auto pr = prop.propagate(state.imu(), t_imu);
        EXPECT_TRUE(pr.has_value());
        state.propagate(pr->x, pr->Phi, pr->Q);
      }
      state.clone(f.t);
      const FrameObservations obs = testing::observations_of(f, calib.camera);
      std::optional<Timestamp> leaving;
      if (state.clones().size() > 11) leaving = state.oldest_clone();
      updater.update(state, obs, leaving);
      if (leaving) state.marginalize_clone(*leaving);
      t_last = f.t;
    }
    const auto pr = prop.propagate(state.imu(), state.imu().t + 33'000'000);
    EXPECT_TRUE(pr.has_value());
    state.propagate(pr->x, pr->Phi, pr->Q);
    const MatX I0 = information_along(state, unobservable_directions(state));
    FrameObservations none;  // every track ends: all go to the MSCKF update
    none.t = t_last + 1;
    const PointUpdateStats st = updater.update(state, none, std::nullopt);
    EXPECT_GT(st.msckf_used, 20);
    const MatX I1 = information_along(state, unobservable_directions(state));
    return (I1 - I0).norm() / I0.norm();
  };
  const double with_fej = information_gain(true), without = information_gain(false);
  std::printf("relative information gained along yaw/position: FEJ %.2e, latest estimates %.2e\n",
              with_fej, without);
  EXPECT_LT(with_fej, 1e-6);
  EXPECT_GT(without, 1e3 * with_fej);  // the check can tell the two apart
}

}  // namespace
}  // namespace pgdvio
