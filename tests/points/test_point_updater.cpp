// Feature-level check of the MSCKF + SLAM point update: a camera-IMU rig flies past a wall of
// points; the state is propagated with the project's IMU propagator from synthetic noisy readings
// of the analytic trajectory, and the point updates must keep it much closer to the truth than
// IMU-only dead reckoning, with a consistent covariance.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cstdlib>
#include <random>

#include "pgdvio/core/so3.hpp"
#include "pgdvio/imu/propagator.hpp"
#include "pgdvio/points/point_projection.hpp"
#include "pgdvio/points/point_updater.hpp"

namespace pgdvio {
namespace {

constexpr double kDt = 0.1;         // frame period, s
constexpr int kFrames = 40;
constexpr int kWindow = 8;          // clones kept
constexpr double kImuRate = 200.0;  // Hz
constexpr double kNoiseScale = 20.0;  // consumer-grade IMU: 20x the default densities
constexpr double kGravity = 9.81;

// The analytic trajectory of the camera: position and orientation of {C} in {G}.
Vec3 cam_position(double t) { return {0.5 * t, 0.2 * std::sin(t), 0.1 * std::cos(1.3 * t)}; }
Vec3 cam_accel(double t) { return {0.0, -0.2 * std::sin(t), -0.169 * std::cos(1.3 * t)}; }
Mat3 cam_rotation(double t) {
  Mat3 base;
  base << 1, 0, 0, 0, 0, 1, 0, -1, 0;  // camera z along +y in {G}
  return exp_so3(Vec3(0.05 * std::sin(t), 0.0, 0.1 * std::sin(0.7 * t))) * base;
}

struct Scene {
  SensorCalibration calib;
  std::vector<Vec3> points;
  std::vector<Mat3> R_GtoI;
  std::vector<Vec3> p_IinG;
};

// The IMU follows the trajectory's position; its orientation is the camera's through R_ItoC.
Mat3 imu_R_GtoI(const SensorCalibration& c, double t) {
  return (cam_rotation(t) * c.R_ItoC).transpose();
}

// Noisy gyro and accelerometer readings of the analytic motion (zero biases).
std::vector<ImuSample> synthesize_imu(const SensorCalibration& c, std::mt19937& rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  const double sg = c.imu.gyro_noise * std::sqrt(kImuRate), sa = c.imu.accel_noise * std::sqrt(kImuRate);
  std::vector<ImuSample> out;
  const int n = static_cast<int>(kFrames * kDt * kImuRate) + 2;
  for (int i = 0; i < n; ++i) {
    const double t = i / kImuRate, h = 1e-4;
    ImuSample s;
    s.t = static_cast<Timestamp>(std::llround(t * 1e9));
    const Mat3 R = imu_R_GtoI(c, t);
    // ω_I from the body-frame rotation increment, a_m = R_GtoI (a_G − g) with g = (0, 0, −9.81).
    s.gyro = log_so3(imu_R_GtoI(c, t - h) * imu_R_GtoI(c, t + h).transpose()) / (2 * h);
    s.accel = R * (cam_accel(t) + Vec3(0, 0, kGravity));
    s.gyro += sg * Vec3(n01(rng), n01(rng), n01(rng));
    s.accel += sa * Vec3(n01(rng), n01(rng), n01(rng));
    out.push_back(s);
  }
  return out;
}

Scene make_scene(std::mt19937& rng) {
  Scene s;
  s.calib.camera.fx = s.calib.camera.fy = 400.0;
  s.calib.camera.cx = 320.0;
  s.calib.camera.cy = 240.0;
  s.calib.R_ItoC = exp_so3(Vec3(0.02, -0.03, 0.01));
  s.calib.p_IinC = Vec3(0.02, 0.01, -0.03);
  std::uniform_real_distribution<double> ux(-2.0, 5.0), uy(3.0, 6.0), uz(-1.5, 1.5);
  for (int i = 0; i < 400; ++i) s.points.emplace_back(ux(rng), uy(rng), uz(rng));
  for (int k = 0; k < kFrames; ++k) {
    s.R_GtoI.push_back(imu_R_GtoI(s.calib, k * kDt));
    s.p_IinG.push_back(cam_position(k * kDt));
  }
  s.calib.imu.gyro_noise *= kNoiseScale;
  s.calib.imu.accel_noise *= kNoiseScale;
  s.calib.imu.gyro_walk *= kNoiseScale;
  s.calib.imu.accel_walk *= kNoiseScale;
  s.calib.imu.rate_hz = kImuRate;
  s.calib.gravity = kGravity;
  return s;
}

FrameObservations observe(const Scene& s, int k, std::mt19937& rng, bool with_depth) {
  std::normal_distribution<double> px(0.0, 1.0), unit(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  FrameObservations f;
  f.t = static_cast<Timestamp>(k) * 100'000'000;
  for (size_t i = 0; i < s.points.size(); ++i) {
    const CameraPose cam = camera_pose(s.R_GtoI[k], s.p_IinG[k], s.calib.R_ItoC, s.calib.p_IinC);
    const Vec3 p_C = cam.R_GtoC * (s.points[i] - cam.p_CinG);
    const auto z = s.calib.camera.project(p_C);
    if (!z || !s.calib.camera.in_image(*z)) continue;
    PointObservation o;
    o.id = i;
    o.pixel = *z + Vec2(px(rng), px(rng));
    o.uv_norm = s.calib.camera.undistort(o.pixel);
    // A third of the points have no depth; the rest carry Kinect-like noise.
    if (with_depth && u01(rng) > 0.33) o.depth = p_C.z() + (0.002 * p_C.z() * p_C.z()) * unit(rng);
    f.points.push_back(o);
  }
  return f;
}

struct RunResult {
  double rms_pos = 0.0;       // over frames, m
  double rms_cross = 0.0;     // position error across the direction of travel (y, z), m
  double rms_theta = 0.0;     // over frames, rad
  double mean_nees = 0.0;     // 6-dof pose NEES averaged over frames
  int slam_added = 0, msckf_used = 0;
  int slam_added_late = 0, msckf_used_late = 0;  // from anchor_lost_from on
  int slam_lost = 0;
  int slam_updates = 0, slam_biased = 0;
  std::size_t slam_at_end = 0;  // SLAM points in the state after the last frame
  double final_pose_trace = 0.0;  // trace of the last frame's 6-dof pose covariance
  double depth_scale = 1.0, depth_scale_sigma = 0.0;  // the state's at the end
};

/// The depth images read (1 + error) times the true depth; `estimate`: the state estimates the
/// scale (StateOptions::estimate_depth_scale).
struct DepthScalePlan {
  double error = 0.0;
  bool estimate = false;
};

/// The tracker carries each track's anchor apart from KLT's pixel (TrackerOptions::
/// anchor_klt_pixel): the observations' anchor is the simulated pixel, KLT's pixel that plus
/// `klt_jitter_px` of noise per axis and frame; from `lost_from` on no track has an anchor, from
/// `reanchor_at` on each has a second one (the next epoch); every `miss_every`-th frame the
/// alignment misses.
struct AnchorPlan {
  bool on = false;
  double klt_jitter_px = 0.0;
  int lost_from = -1;
  int reanchor_at = -1;
  int miss_every = 0;
  /// The anchor's pixel is off by k times this along x in frame k: a track that slides by a
  /// constant step per update.
  double drift_step_px = 0.0;
};

/// `anchor_lost_from` >= 0: every observation from that frame on is marked as no longer held to
/// its track's first window (PointObservation::anchor_lost).
void run(int seed, bool do_update, bool with_depth, bool estimate_extrinsics, RunResult& out,
         double slam_drift_px = 0.0, int anchor_lost_from = -1, const AnchorPlan& plan = {},
         int slam_bias_window = 0, const DepthScalePlan& depth_scale = {}) {
  if (plan.on) anchor_lost_from = plan.lost_from >= 0 ? plan.lost_from : plan.reanchor_at;
  std::normal_distribution<double> jitter(0.0, plan.klt_jitter_px > 0.0 ? plan.klt_jitter_px : 1.0);
  std::mt19937 jitter_rng(seed + 1000);  // apart, so the other noise is the same with and without
  std::mt19937 rng(seed);
  const Scene s = make_scene(rng);
  StateOptions so;
  so.estimate_extrinsics = estimate_extrinsics;
  so.estimate_time_offset = false;
  so.estimate_depth_scale = depth_scale.estimate;
  State state(so, s.calib);
  ImuState imu;
  imu.R_GtoI = s.R_GtoI[0];
  imu.p_IinG = s.p_IinG[0];
  imu.v_IinG = Vec3(0.5, 0.2, 0.0);  // d/dt cam_position at 0
  state.set_imu(imu);
  // A tight prior: the point updates must limit the growth of the error, not fix a bad start.
  Vec15 sd;
  sd << Vec3::Constant(1e-4), Vec3::Constant(1e-4), Vec3::Constant(1e-3), Vec3::Constant(1e-4),
      Vec3::Constant(1e-3);
  state.set_imu_covariance(sd.array().square().matrix().asDiagonal());
  PointUpdaterOptions po;
  po.triangulation.use_depth = with_depth;
  po.slam_drift_px = slam_drift_px;
  po.slam_bias_window = slam_bias_window;
  PointUpdater updater(po);
  Propagator prop(s.calib.imu, s.calib.gravity);
  for (const ImuSample& m : synthesize_imu(s.calib, rng)) prop.feed(m);
  for (int k = 0; k < kFrames; ++k) {
    if (k > 0) {
      const auto pr = prop.propagate(state.imu(), static_cast<Timestamp>(k) * 100'000'000);
      ASSERT_TRUE(pr.has_value());
      state.propagate(pr->x, pr->Phi, pr->Q);
    }
    FrameObservations obs = observe(s, k, rng, with_depth);
    for (PointObservation& o : obs.points) o.depth *= 1.0 + depth_scale.error;
    if (plan.on) {
      for (PointObservation& o : obs.points) {
        PointObservation::Anchor a;
        a.valid = !(plan.miss_every > 0 && k % plan.miss_every == plan.miss_every - 1);
        a.pixel = o.pixel + Vec2(plan.drift_step_px * k, 0.0);
        a.uv_norm = s.calib.camera.undistort(a.pixel);
        a.depth = o.depth;
        a.epoch = plan.reanchor_at >= 0 && k >= plan.reanchor_at ? 1 : 0;
        if (plan.lost_from >= 0 && k >= plan.lost_from) {
          a.valid = false;
          o.anchor_lost = true;
        }
        o.anchor = a;
        if (plan.klt_jitter_px > 0.0) {
          o.pixel += Vec2(jitter(jitter_rng), jitter(jitter_rng));
          o.uv_norm = s.calib.camera.undistort(o.pixel);
        }
      }
    } else if (anchor_lost_from >= 0 && k >= anchor_lost_from) {
      for (PointObservation& o : obs.points) o.anchor_lost = true;
    }
    state.clone(obs.t);
    std::optional<Timestamp> marg;
    if (static_cast<int>(state.clones().size()) > kWindow) marg = state.oldest_clone();
    if (do_update) {
      const PointUpdateStats st = updater.update(state, obs, marg);
      out.slam_added += st.slam_added;
      out.msckf_used += st.msckf_used;
      out.slam_lost += st.slam_lost;
      out.slam_updates += st.slam_updated;
      out.slam_biased += st.slam_biased;
      if (anchor_lost_from >= 0 && k >= anchor_lost_from) {
        out.slam_added_late += st.slam_added;
        out.msckf_used_late += st.msckf_used;
      }
    }
    if (marg) state.marginalize_clone(*marg);
    // Errors in the state's convention: R_ItoG = R̂_ItoG Exp(δθ), p = p̂ + δp.
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = log_so3(state.imu().R_ItoG().transpose() * s.R_GtoI[k].transpose());
    e.tail<3>() = s.p_IinG[k] - state.imu().p_IinG;
    const Eigen::Matrix<double, 6, 6> P = state.covariance().topLeftCorner<6, 6>();
    out.rms_theta += e.head<3>().squaredNorm();
    out.rms_pos += e.tail<3>().squaredNorm();
    out.rms_cross += e.tail<2>().squaredNorm();
    if (k > 0) out.mean_nees += e.dot(P.ldlt().solve(e));
    out.final_pose_trace = P.trace();
  }
  out.slam_at_end = state.points().size();
  out.depth_scale = state.depth_scale();
  if (state.depth_scale_var().active())
    out.depth_scale_sigma = std::sqrt(state.covariance()(state.depth_scale_var().offset, state.depth_scale_var().offset));
  out.rms_theta = std::sqrt(out.rms_theta / kFrames);
  out.rms_pos = std::sqrt(out.rms_pos / kFrames);
  out.rms_cross = std::sqrt(out.rms_cross / kFrames);
  out.mean_nees /= kFrames - 1;
}

RunResult run(int seed, bool do_update, bool with_depth, bool estimate_extrinsics) {
  RunResult out;
  run(seed, do_update, with_depth, estimate_extrinsics, out);
  return out;
}

TEST(PointUpdater, UpdatesShrinkTheDriftWithDepth) {
  double pos_upd = 0, pos_none = 0, th_upd = 0, th_none = 0, nees = 0;
  constexpr int kSeeds = 5;
  for (int seed = 0; seed < kSeeds; ++seed) {
    const RunResult u = run(seed, true, true, false);
    const RunResult n = run(seed, false, true, false);
    EXPECT_GT(u.msckf_used, 500);
    EXPECT_GT(u.slam_added, 20);
    EXPECT_LT(u.rms_pos, 0.5 * n.rms_pos) << "seed " << seed;
    pos_upd += u.rms_pos;
    pos_none += n.rms_pos;
    th_upd += u.rms_theta;
    th_none += n.rms_theta;
    nees += u.mean_nees;
  }
  // Measured: position 5-30x smaller than dead reckoning, orientation ~2.5x (yaw is unobservable).
  EXPECT_LT(pos_upd, 0.2 * pos_none);
  EXPECT_LT(th_upd, 0.6 * th_none);
  // Consistency: the 6-dof pose NEES averages near 6 (measured 5.9 over these seeds).
  EXPECT_GT(nees / kSeeds, 3.0);
  EXPECT_LT(nees / kSeeds, 10.0);
}

TEST(PointUpdater, DriftingSlamPointsCarryLessInformation) {
  // slam_drift_px: a SLAM point's covariance grows each frame it is observed, so the same
  // observations pin the pose down less: a larger pose covariance, still far better than dead
  // reckoning.
  for (int seed = 0; seed < 3; ++seed) {
    RunResult fixed, drifting, none;
    run(seed, true, true, false, fixed);
    run(seed, true, true, false, drifting, 0.5);
    run(seed, false, true, false, none);
    EXPECT_GT(drifting.slam_added, 20);
    EXPECT_GT(drifting.final_pose_trace, fixed.final_pose_trace) << "seed " << seed;
    EXPECT_LT(drifting.rms_pos, 0.5 * none.rms_pos) << "seed " << seed;
  }
}

TEST(PointUpdater, TracksThatLoseTheirAnchorAreNoSlamPoints) {
  // reference_anchor: a track whose pixel no longer matches its first window goes on with KLT's
  // pixel, whose error adds up frame to frame. Its SLAM point is marginalized, it is not promoted
  // again, and it still serves the MSCKF.
  for (int seed = 0; seed < 3; ++seed) {
    RunResult anchored, lost, none;
    run(seed, true, true, false, anchored);
    run(seed, true, true, false, lost, 0.0, kFrames / 2);
    run(seed, false, true, false, none);
    EXPECT_GT(anchored.slam_at_end, 10u) << "seed " << seed;
    EXPECT_GT(lost.slam_added, 20) << "seed " << seed;   // before the anchors are lost
    EXPECT_GE(lost.slam_lost, 10) << "seed " << seed;    // marginalized when they are
    EXPECT_EQ(lost.slam_added_late, 0) << "seed " << seed;
    EXPECT_EQ(lost.slam_at_end, 0u) << "seed " << seed;
    EXPECT_GT(lost.msckf_used_late, 100) << "seed " << seed;
    EXPECT_LT(lost.rms_pos, 0.5 * none.rms_pos) << "seed " << seed;
  }
}

TEST(PointUpdater, SlamPointsAreSeenAtTheirAnchorAndEndWithIt) {
  // anchor_klt_pixel: the SLAM points are made of the anchor's pixels. With KLT's pixels 3 px off
  // at random (per axis and frame), the SLAM points still fit the anchors: as many promoted, and
  // as accurate, as with KLT at the anchor's pixel.
  for (int seed = 0; seed < 3; ++seed) {
    RunResult exact, jittered, lost, reanchored, missing, none;
    run(seed, true, true, false, exact, 0.0, -1, {true});
    run(seed, true, true, false, jittered, 0.0, -1, {true, 3.0});
    run(seed, false, true, false, none);
    EXPECT_GT(jittered.slam_added, 20) << "seed " << seed;
    EXPECT_GT(jittered.slam_at_end, 10u) << "seed " << seed;
    EXPECT_GE(jittered.slam_added, exact.slam_added - 5) << "seed " << seed;
    EXPECT_LT(jittered.rms_pos, 0.5 * none.rms_pos) << "seed " << seed;
    // Anchors lost half-way: the SLAM points end, none is promoted again, the tracks go on for
    // the MSCKF (at KLT's pixels).
    run(seed, true, true, false, lost, 0.0, -1, {true, 0.0, kFrames / 2});
    EXPECT_GT(lost.slam_added, 20) << "seed " << seed;
    EXPECT_GE(lost.slam_lost, 10) << "seed " << seed;
    EXPECT_EQ(lost.slam_added_late, 0) << "seed " << seed;
    EXPECT_EQ(lost.slam_at_end, 0u) << "seed " << seed;
    EXPECT_GT(lost.msckf_used_late, 100) << "seed " << seed;
    // A new anchor half-way (reanchor): the old SLAM points end with their anchors, and the
    // tracks become SLAM points again once the new anchor spans slam_track_length clones.
    run(seed, true, true, false, reanchored, 0.0, -1, {true, 0.0, -1, kFrames / 2});
    EXPECT_GE(reanchored.slam_lost, 10) << "seed " << seed;
    EXPECT_GT(reanchored.slam_added_late, 10) << "seed " << seed;
    EXPECT_GT(reanchored.slam_at_end, 10u) << "seed " << seed;
    // A frame the alignment misses (every third here) leaves its SLAM points in the state.
    run(seed, true, true, false, missing, 0.0, -1, {true, 0.0, -1, -1, 3});
    EXPECT_GT(missing.slam_at_end, 10u) << "seed " << seed;
    EXPECT_LT(missing.rms_pos, 0.5 * none.rms_pos) << "seed " << seed;
    std::printf("seed %d: SLAM points added exact %d, KLT jittered %d (rms %.4f / %.4f m, IMU only %.4f); "
                "lost %d, re-anchored: %d lost, %d added late; misses: %zu at the end\n",
                seed, exact.slam_added, jittered.slam_added, exact.rms_pos, jittered.rms_pos, none.rms_pos,
                lost.slam_lost, reanchored.slam_lost, reanchored.slam_added_late, missing.slam_at_end);
  }
}

TEST(InnovationBiasTest, DropsAConstantStepWithinABoundAndKeepsWhiteNoise) {
  constexpr int kWindow = 30;
  constexpr double kConfidence = 0.99;
  std::mt19937 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  // White N(0, I) innovations: once the window is full, each update is one test at the
  // quantile's level, so about 1 % of them fail.
  long tests = 0, failed = 0;
  for (int point = 0; point < 1000; ++point) {
    InnovationBiasTest t(kWindow, kConfidence);
    for (int k = 0; k < 100; ++k) {
      const bool biased = t.add(Vec2(n01(rng), n01(rng)));
      if (k + 1 >= kWindow) {
        ++tests;
        failed += biased;
      } else {
        EXPECT_FALSE(biased);  // no verdict before the window is full
      }
    }
  }
  const double rate = static_cast<double>(failed) / static_cast<double>(tests);
  EXPECT_GT(rate, 0.005);
  EXPECT_LT(rate, 0.015);
  // A track that slides by a constant step (0.1 sigma per update on x): its innovations' mean
  // grows, and the test fails on the update its window fills or soon after, for every seed.
  for (int point = 0; point < 200; ++point) {
    InnovationBiasTest t(kWindow, kConfidence);
    int dropped_at = -1;
    for (int k = 0; k < 200 && dropped_at < 0; ++k)
      if (t.add(Vec2(n01(rng) + 0.1 * k, n01(rng)))) dropped_at = k;
    EXPECT_GE(dropped_at, kWindow - 1);
    EXPECT_LE(dropped_at, kWindow + 5) << "point " << point;
  }
}

TEST(PointUpdater, SlamPointsThatSlideAreDroppedAndConsistentOnesKept) {
  // slam_bias_window: SLAM points whose anchor slides 0.3 px per frame are marginalized by the
  // bias test; with the same observations undisturbed few tests fail.
  for (int seed = 0; seed < 3; ++seed) {
    RunResult white, sliding, off;
    run(seed, true, true, false, white, 0.0, -1, {true}, 10);
    run(seed, true, true, false, sliding, 0.0, -1, {true, 0.0, -1, -1, 0, 0.3}, 10);
    run(seed, true, true, false, off, 0.0, -1, {true, 0.0, -1, -1, 0, 0.3}, 0);
    EXPECT_EQ(off.slam_biased, 0);
    EXPECT_GT(white.slam_updates, 500) << "seed " << seed;
    EXPECT_LE(white.slam_biased, 0.02 * white.slam_updates) << "seed " << seed;
    EXPECT_GT(sliding.slam_added, 20) << "seed " << seed;
    EXPECT_GE(sliding.slam_biased, sliding.slam_added / 2) << "seed " << seed;
    EXPECT_LT(sliding.slam_at_end, off.slam_at_end) << "seed " << seed;
    std::printf("seed %d: white %d of %d updates dropped; sliding %d of %d SLAM points dropped, %zu left "
                "(%zu without the test)\n",
                seed, white.slam_biased, white.slam_updates, sliding.slam_biased, sliding.slam_added,
                sliding.slam_at_end, off.slam_at_end);
  }
}

TEST(PointUpdater, DepthFusionBeatsMonoAndBothBeatDeadReckoning) {
  double depth = 0, mono = 0, none = 0;
  for (int seed = 10; seed < 13; ++seed) {
    depth += run(seed, true, true, false).rms_pos;
    mono += run(seed, true, false, false).rms_pos;
    none += run(seed, false, false, false).rms_pos;
  }
  std::printf("rms position summed over 3 seeds: depth %.4f  mono %.4f  IMU only %.4f m\n", depth,
              mono, none);
  EXPECT_LT(mono, 0.9 * none);
  EXPECT_LT(depth, 0.3 * mono);  // measured 0.16 with depth rows (0.71 with the 2D-only model)
}

// Depth that reads 3 % too far (a structured-light sensor's drifted calibration) scales the map
// the depth rows tie the poses to; only the IMU holds the true scale. Over these 4 s of a
// consumer-grade IMU the scale is weakly observable (its sigma falls from the prior's 0.02 to about
// 0.014), so the estimate must move toward the error, by about half of it, and stay consistent;
// held, it never moves. (The whole pipeline on 12 s of rendered images: Faults.DepthScaleErrorWithTheScaleEstimated.)
TEST(PointUpdater, DepthScaleIsEstimatedOnlineAndMovesTowardTheError) {
  for (int seed = 10; seed < 13; ++seed) {
    RunResult held, estimated, clean_estimated;
    run(seed, true, true, false, held, 0.0, -1, {}, 0, {0.03, false});
    run(seed, true, true, false, estimated, 0.0, -1, {}, 0, {0.03, true});
    run(seed, true, true, false, clean_estimated, 0.0, -1, {}, 0, {0.0, true});
    std::printf("seed %d: 3%% scale error: rms position held %.4f m, estimated %.4f m (scale %.4f +- %.4f); "
                "no error, estimated: %.4f m (scale %.4f +- %.4f)\n",
                seed, held.rms_pos, estimated.rms_pos, estimated.depth_scale, estimated.depth_scale_sigma,
                clean_estimated.rms_pos, clean_estimated.depth_scale, clean_estimated.depth_scale_sigma);
    EXPECT_EQ(held.depth_scale, 1.0);
    EXPECT_NEAR(estimated.depth_scale, 1.03, 3.0 * estimated.depth_scale_sigma);
    EXPECT_NEAR(clean_estimated.depth_scale, 1.0, 3.0 * clean_estimated.depth_scale_sigma);
    EXPECT_GT(estimated.depth_scale - clean_estimated.depth_scale, 0.01);  // measured 0.013-0.015
    EXPECT_LT(estimated.depth_scale_sigma, 0.015);
  }
}

TEST(PointUpdater, OnlineExtrinsicsStillConverge) {
  const RunResult ext = run(12, true, true, true);
  const RunResult ext_none = run(12, false, true, true);
  EXPECT_LT(ext.rms_pos, 0.5 * ext_none.rms_pos);
  EXPECT_LT(ext.mean_nees, 12.0);
}

// Creeping 1 mm per frame, a track without depth has almost no parallax (a point 3-6 m away is
// triangulated, but only to about its own range): it must stay an MSCKF track (used when its
// oldest clone leaves), never a SLAM point; with depth the same tracks are promoted.
TEST(PointUpdater, PromotesOnlyWellConstrainedTracks) {
  for (const bool with_depth : {false, true}) {
    std::mt19937 rng(5);
    const Scene s = make_scene(rng);
    StateOptions so;
    so.estimate_extrinsics = so.estimate_time_offset = false;
    State state(so, s.calib);
    ImuState imu;
    imu.R_GtoI = s.R_GtoI[0];
    imu.p_IinG = s.p_IinG[0];
    state.set_imu(imu);
    state.set_imu_covariance(Mat15(1e-6 * Mat15::Identity()));
    PointUpdaterOptions po;
    po.triangulation.use_depth = with_depth;
    PointUpdater updater(po);
    int not_constrained = 0, added = 0, candidates = 0;
    for (int k = 0; k < 3 * kWindow; ++k) {
      Scene moved = s;
      moved.p_IinG[0] += Vec3(1e-3 * k, 0.0, 0.0);
      imu.p_IinG = moved.p_IinG[0];
      state.set_imu(imu);
      FrameObservations obs = observe(moved, 0, rng, with_depth);
      obs.t = static_cast<Timestamp>(k) * 100'000'000;
      state.clone(obs.t);
      std::optional<Timestamp> marg;
      if (static_cast<int>(state.clones().size()) > kWindow) marg = state.oldest_clone();
      const PointUpdateStats st = updater.update(state, obs, marg);
      if (marg) state.marginalize_clone(*marg);
      not_constrained += st.slam_not_constrained;
      added += st.slam_added;
      candidates += st.msckf_candidates;
    }
    if (with_depth) {
      EXPECT_EQ(added, po.max_slam_points);
    } else {
      EXPECT_EQ(added, 0);
      EXPECT_TRUE(updater.slam_ids().empty());
      EXPECT_GT(not_constrained, 0);
      EXPECT_GT(candidates, 0);  // the long tracks reached the MSCKF when their clone left
    }
  }
}

TEST(PointUpdater, IsDeterministic) {
  const RunResult a = run(4, true, true, true), b = run(4, true, true, true);
  EXPECT_EQ(a.rms_pos, b.rms_pos);
  EXPECT_EQ(a.rms_theta, b.rms_theta);
}

TEST(PointUpdater, Chi2ThresholdsMatchTheTable) {
  PointUpdater u;
  EXPECT_NEAR(u.chi2_threshold(1), 3.841459, 1e-5);
  EXPECT_NEAR(u.chi2_threshold(2), 5.991465, 1e-5);
  EXPECT_NEAR(u.chi2_threshold(10), 18.307038, 1e-5);
  PointUpdaterOptions o;
  o.chi2_confidence = 0.99;
  PointUpdater v(o);
  EXPECT_NEAR(v.chi2_threshold(2), 9.210340, 1e-5);
}

}  // namespace
}  // namespace pgdvio
