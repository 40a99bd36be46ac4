// Faults the estimator survives (docs/robustness.md): each injected through the scene's
// `faults:` section (or a moving box, or the calibration perturbation) into the office drive's
// first 12 s at 320x240, compared with the clean run on seeds 1-3.
#include "fault_runs.hpp"
#include "plain_tracker.hpp"
#include "plain_wall_scene.hpp"

#include "pgdvio/sim/scene.hpp"

namespace pgdvio {
namespace {

using testing::expect_survives;

sim::Scene office() { return sim::load_scene(std::string(PGDVIO_SOURCE_DIR) + "/scenes/office.yaml"); }

/// The office scene with one change.
sim::Scene office_with(const std::function<void(sim::Scene&)>& change) {
  sim::Scene s = office();
  change(s);
  sim::validate_scene(s);
  return s;
}

// The drive starts at 3 s (after the still start) and passes x = 5 m around 8 s.

TEST(Faults, RandomFrameDrops) {
  expect_survives("10% frame drops", office(), office_with([](sim::Scene& s) { s.faults.frame_drop_prob = 0.1; }));
}

TEST(Faults, BurstOfFrameDrops) {
  const auto runs = expect_survives("1 s burst of drops", office(), office_with([](sim::Scene& s) {
    s.faults.drop_burst_start = 7.0;
    s.faults.drop_burst_duration = 1.0;
  }));
  for (const auto& r : runs) EXPECT_GE(r.longest_pose_gap_s, 0.95);  // the burst happened
}

TEST(Faults, ImuGap) {
  expect_survives("200 ms IMU gap", office(), office_with([](sim::Scene& s) {
    s.faults.imu_gap_start = 7.0;
    s.faults.imu_gap_duration = 0.2;
  }));
}

TEST(Faults, FramesWithoutDepth) {
  expect_survives("30% frames without depth", office(),
                  office_with([](sim::Scene& s) { s.faults.depth_drop_prob = 0.3; }));
}

TEST(Faults, DepthScaleError) {
  expect_survives("depth 3% too far", office(), office_with([](sim::Scene& s) { s.faults.depth_scale_error = 0.03; }));
}

// With the anchored tracker the clean run is 2.8x better (0.0066 against 0.0186 m) and a 3 %
// depth scale error costs it 6.3x (0.0423 m): the tracks no longer drift, so the map the depth
// scales is all that is left. Estimated online (estimator.state.estimate_depth_scale) the scale
// is found (1.028-1.032 on seeds 1-3, 0.997-1.002 without the error) and the error is gone.
TEST(Faults, DepthScaleErrorWithAnchoredTracksAndTheScaleEstimated) {
  testing::FaultRunSetup setup;
  setup.options.tracker = testing::anchored_tracker();
  setup.options.state.estimate_depth_scale = true;
  expect_survives("depth 3% too far (anchored tracks, scale estimated)", office(),
                  office_with([](sim::Scene& s) { s.faults.depth_scale_error = 0.03; }), {1, 2, 3}, setup);
}

TEST(Faults, TimestampJitter) {
  expect_survives("2 ms stamp jitter", office(), office_with([](sim::Scene& s) { s.faults.timestamp_jitter = 0.002; }));
}

TEST(Faults, FastRotation) {
  expect_survives("360 deg turn at 300 deg/s", office(), office_with([](sim::Scene& s) {
    s.faults.spin_start = 6.0;
    s.faults.spin_angle_deg = 360.0;
    s.faults.spin_rate_deg = 300.0;
  }));
}

TEST(Faults, InitialCalibrationOff) {
  expect_survives("calibration off by 2 deg, 2 cm, 10 ms", office(), office_with([](sim::Scene& s) {
    s.sensors.calibration.perturb_rotation_deg = 2.0;
    s.sensors.calibration.perturb_translation = 0.02;
    s.sensors.calibration.perturb_time_offset = 0.010;
  }));
}

TEST(Faults, MovingPersonSizedBox) {
  // 0.4 m x 0.5 m x 1.8 m, richly textured, walking across the camera's path at 1.2 m/s
  // between 5.5 s and 8.5 s, 1-3 m ahead of it.
  expect_survives("person-sized box crossing", office(), office_with([](sim::Scene& s) {
    sim::Box b;
    b.min = Eigen::Vector3d(6.4, 4.7, 0.0);
    b.max = Eigen::Vector3d(6.8, 5.2, 1.8);
    b.texture = sim::Texture::kNoise;
    b.velocity = Eigen::Vector3d(0.0, -1.2, 0.0);
    b.move_start = 5.5;
    b.move_duration = 3.0;
    s.boxes.push_back(b);
  }));
}

// NOT YET SURVIVED within 2x: the filter keeps running through the 2.6 s without features, but
// ends at a median ATE of 0.044 m against 0.0093 m clean (4.7x; docs/robustness.md). Both runs
// render like a camera that integrates over its pixels (sensors.camera.area_samples 4, as the
// real-camera presets; over the texture and across geometry edges): point-sampled, the brick
// wall's sub-pixel mortar aliased and its tracks slid 2-4 px a frame on the return from the wall
// (0.057 m against 0.0135 m, 4.2x); area-sampled they do not, and the return is consistent. The
// filter itself bridges the blank consistently on exact tracks (test_plain_wall_filter.cpp).
// What is left is the approach: floor tracks whose KLT window reaches the corner where the floor
// meets the blank wall follow the corner, which lies farther and moves slower than their points,
// and take the velocity along the drive off before the blank; then the motion along the wall
// after the return. Drawing the corner sub-pixel does not change that (4.73x against 4.78x),
// and its tracks then last into the blank a frame longer (seed 1: 2.47 s without a visual
// update, one frame under the 2.5 s checked below).
// A depth check on the window (tracker.max_window_crease) ends those tracks, and with
// tracker.reference_align in `planes` mode the ratio is 1.65x on seeds 1-3 but 2.1x on seeds
// 1-5; both cost TUM fr1/rpy, and neither a noise-scaled nor a depth-edge-sparing form of the
// check kept fr1/rpy's figures, so the defaults stay and the test stays disabled. Run it with
// --gtest_also_run_disabled_tests. What the error is made of: docs/robustness.md and
// plain_wall_diag.cpp. The anchored tracker (next test) in `points` mode gives 3.4x: with the
// truth for its tracks still 2.8x, because its crease check ends the corner tracks the approach
// needs; and even exact tracks give 3.2x of an exact clean run (test_plain_wall_filter.cpp).
// With the default tracker, the truth for the tracks starting within 0.3 m of the plain wall
// alone gives 1.14x: the fix is a tracker that observes those where their surface point is.
TEST(Faults, DISABLED_FacingAPlainWall) {
  testing::FaultRunSetup setup;
  setup.duration = 20.0;
  sim::Scene clean = testing::wall_room("noise"), faulty = testing::wall_room("plain");
  clean.sensors.camera.area_samples = faulty.sensors.camera.area_samples = 4;
  const auto runs = expect_survives("3 s facing a plain wall", clean, faulty, {1, 2, 3}, setup);
  // The wall took the features away for at least 2.5 s.
  for (const auto& r : runs) EXPECT_GE(r.health.imu_only_longest_s, 2.5);
}

// The same fault survived, by a configuration that is not the default: `planes` mode (the blank
// wall is a plane, which observes the distance to it and the yaw through the featureless stretch)
// with the tracker's anchored similarity alignment (tracker.reference_anchor,
// reference_similarity, max_window_crease 0.03, reanchor, anchor_misses 3), which ends the floor
// tracks that slid along the corner and holds the rest to their first window. Seeds 1-5
// (docs/robustness.md, "The plain wall survived"): median 0.0061 -> 0.0092 m, 1.5x; over seeds
// 1-3 1.2x. With the default tracker `planes` mode gives 4.7x, and `points` mode with this
// tracker 3.4x (5.3x by default), so neither part alone holds it.
TEST(Faults, FacingAPlainWallInPlanesModeWithAnchoredTracks) {
  testing::FaultRunSetup setup;
  setup.duration = 20.0;
  setup.options.mode = "planes";
  TrackerOptions& t = setup.options.tracker;
  t.reference_anchor = t.reference_similarity = t.reanchor = true;
  t.max_window_crease = 0.03;
  t.anchor_misses = 3;
  sim::Scene clean = testing::wall_room("noise"), faulty = testing::wall_room("plain");
  clean.sensors.camera.area_samples = faulty.sensors.camera.area_samples = 4;
  expect_survives("3 s facing a plain wall (planes, anchored tracks)", clean, faulty, {1, 2, 3, 4, 5}, setup);
}

// Tracking truly lost: the lens covered for 5 s (black frames without depth). After
// health.lost_after = 3 s without a visual update the filter says so, dead-reckons the poses of
// the black frames, and re-initializes from the moving start (depth + IMU) once the images are
// back. (Frames that stop coming are no loss: the first frames after a 4 s burst of drops
// update the filter through the tracks that ended, and it goes on.)
TEST(Recovery, ReinitializesAfterTheLensWasCovered) {
  const sim::Scene faulty = office_with([](sim::Scene& s) {
    s.faults.blackout_start = 6.0;
    s.faults.blackout_duration = 5.0;
  });
  testing::FaultRunSetup setup;
  setup.duration = 15.0;
  for (std::int64_t seed : {1, 2, 3}) {
    const testing::FaultRun clean = testing::run_faulty(office(), seed, setup);
    const testing::FaultRun r = testing::run_faulty(faulty, seed, setup);
    std::printf("seed %ld: clean ATE %.4f m, lens covered %.4f m; %zu lost intervals", static_cast<long>(seed),
                clean.ate, r.ate, r.health.lost_intervals.size());
    for (const auto& [a, b] : r.health.lost_intervals) std::printf(" [%.2f, %.2f]", a, b);
    std::printf(", %ld re-initializations, %ld dead-reckoned poses\n", r.health.reinitializations,
                r.health.frames_dead_reckoned);
    EXPECT_TRUE(r.all_finite);
    ASSERT_GE(r.health.lost_intervals.size(), 1u);
    EXPECT_EQ(r.health.reinitializations, static_cast<long>(r.health.lost_intervals.size()));
    const auto& [from, to] = r.health.lost_intervals.front();
    // Lost about 3 s into the blackout (the sequence starts at 1 s; the last update may come a
    // frame or two into it), back within 2 s of its end.
    EXPECT_NEAR(from, 1.0 + 6.0 + 3.0, 0.3);
    EXPECT_GT(to, 1.0 + 11.0);
    EXPECT_LT(to, 1.0 + 11.0 + 2.0);
    EXPECT_GT(r.health.frames_dead_reckoned, 0);
    EXPECT_LT(r.last_pose_gap_s, 0.5);
    EXPECT_GE(r.poses, r.frames_delivered - r.stats.frames_before_init - 10);
    // The pose continues through the restart: it is anchored where the lost filter was.
    EXPECT_LT(r.ate, 0.5);
  }
}

}  // namespace
}  // namespace pgdvio
