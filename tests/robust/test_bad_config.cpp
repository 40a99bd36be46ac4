// Bad configuration files through the real `pgdvio run`: missing, not YAML, unknown keys, values
// of the wrong type, out of range, not finite, or contradicting each other. Each is refused with
// one error line naming the key, exit code 2, and no output folder (docs/robustness.md).
#include <gtest/gtest.h>

#include "dataset_edit.hpp"

namespace pgdvio::robust {
namespace {

struct ConfigCase {
  const char* name;
  const char* yaml;
  const char* message;      ///< must appear in the error line
  const char* extra = "";   ///< more command-line arguments
};

// One entry per kind of bad configuration (docs/robustness.md names them by `name`).
const ConfigCase kCases[] = {
    {"YamlSyntax", "estimator: {mode: [points\n", "YAML syntax"},
    {"UnknownKey", "estimator:\n  trackr: {}\n", "unknown key 'estimator.trackr'"},
    {"WrongType", "estimator:\n  max_clones: many\n", "estimator.max_clones: expected"},
    {"UnknownMode", "estimator:\n  mode: everything\n", "expected points, planes, full or mono"},
    {"TooFewClones", "estimator:\n  max_clones: 1\n", "estimator.max_clones: must be at least 2"},
    {"KltWindowTooSmall", "estimator:\n  tracker:\n    klt_window: 1\n", "estimator.tracker.klt_window: must be at least 3"},
    {"ProbabilityAboveOne", "estimator:\n  points:\n    chi2_confidence: 1.5\n",
     "estimator.points.chi2_confidence: must be in (0, 1)"},
    {"NotFinite", "estimator:\n  points:\n    pixel_sigma: .nan\n", "estimator.points.pixel_sigma: must be a finite number"},
    {"SigmaNotPositive", "estimator:\n  init:\n    sigma_velocity: 0\n", "estimator.init.sigma_velocity: must be > 0"},
    {"UnknownMatcher", "estimator:\n  drift:\n    detector:\n      matcher: hungarian\n",
     "estimator.drift.detector.matcher: expected fgm or spectral, got 'hungarian'", "--mode full"},
    {"DriftEveryZeroFrames", "estimator:\n  drift:\n    every_frames: 0\n", "estimator.drift.every_frames: must be at least 1"},
    {"MinAboveMax", "estimator:\n  points:\n    triangulation:\n      min_distance: 50\n",
     "estimator.points.triangulation.min_distance: must be below estimator.points.triangulation.max_distance"},
    {"WindowBelowMinSamples", "estimator:\n  points:\n    noise:\n      window: 10\n",
     "estimator.points.noise.window: must be at least 40"},
    {"BothExtrinsics",
     "sensors:\n  T_ItoC: [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]\n  T_CtoI: [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]\n",
     "give T_ItoC or T_CtoI, not both"},
    {"ExtrinsicNotRigid", "sensors:\n  T_ItoC: [2,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]\n", "sensors.T_ItoC is not a rigid transform"},
    {"ImuRateNegative", "sensors:\n  imu:\n    rate_hz: -200\n", "calibration: IMU rate -200.000000 Hz is outside"},
    {"ImuNoiseZero", "sensors:\n  imu:\n    gyro_noise: 0\n", "IMU noise densities must be positive and finite"},
    {"GravityZero", "sensors:\n  gravity: 0\n", "calibration: gravity 0.000000 m/s^2 is outside (0, 100]"},
    {"TimeOffsetOutOfRange", "sensors:\n  time_offset: 5000\n", "sensors.time_offset: must be within"},
    {"FocalLengthNegative", "sensors:\n  camera:\n    fx: -100\n", "focal length must be positive"},
    {"ImageSizeOutOfRange", "sensors:\n  camera:\n    width: 100000\n", "sensors.camera: image size outside"},
    {"DistortionOfTheOtherModel", "sensors:\n  camera:\n    k4: 0.1\n", "k4 belongs to the equidistant model"},
    {"DepthScaleZero", "dataset:\n  depth_scale: 0\n", "dataset.depth_scale: must be > 0"},
    {"UnknownFormat", "dataset:\n  format: kitti\n", "dataset.format: expected auto, cid_sims, tum, bag, realsense or ros2"},
};

class BadConfig : public SequenceTest, public ::testing::WithParamInterface<ConfigCase> {};

TEST_P(BadConfig, IsRefusedNamingTheKey) {
  const ConfigCase& c = GetParam();
  expect_refused(run_with_config(base_, c.yaml, c.extra), c.message, out());
}

INSTANTIATE_TEST_SUITE_P(Kinds, BadConfig, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<ConfigCase>& i) { return std::string(i.param.name); });

using ConfigFile = SequenceTest;

TEST_F(ConfigFile, Missing) {
  expect_refused(run(base_, "--config " + tmp_.path() + "/none.yaml"), "none.yaml: no such file", out());
}

TEST_F(ConfigFile, ErrorLineNamesTheLine) {
  // Line 4 holds the bad value: the message says FILE:4.
  const CliResult r = run_with_config(base_, "# a comment\nestimator:\n  tracker:\n    klt_window: 2\n");
  expect_refused(r, "config.yaml:4: estimator.tracker.klt_window", out());
}

TEST_F(ConfigFile, DefaultsPassTheChecks) {
  // Every option at its default, written out in full by `pgdvio config`, is accepted.
  const CliResult dump = run_cli("config", tmp_.path(), tmp_.path() + "/full.yaml");
  ASSERT_EQ(dump.code, 0) << dump.err;
  const CliResult r = run(base_, "--config " + tmp_.path() + "/full.yaml --mode full");
  EXPECT_EQ(r.code, 0) << r.err;
}

}  // namespace
}  // namespace pgdvio::robust
