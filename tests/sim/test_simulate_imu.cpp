// simulate-imu on real motion-capture ground truth: the fitted curve follows the input, and
// the synthesised IMU readings integrate back onto the input trajectory (docs/simulator.md).
#include <gtest/gtest.h>

#include <filesystem>

#include "pgdvio/core/so3.hpp"
#include "pgdvio/io/trajectory.hpp"
#include "pgdvio/sim/imu_synthesis.hpp"

namespace pgdvio::sim {
namespace {

struct Result {
  TrajectoryFit fit;
  double median_err = 0, max_err = 0, max_rot_deg = 0;
  int windows = 0;
};

/// Integrates the bias-corrected noisy readings over 1 s windows (midpoint rule at 200 Hz)
/// from the fitted state, against the input pose 1 s later.
Result evaluate(const std::string& file) {
  TrajectoryReadOptions ro;
  ro.keep_first_duplicate = true;  // fr2/desk repeats one stamp
  const pgdvio::Trajectory in = read_tum_trajectory(file, ro);
  Result r;
  r.fit = fit_trajectory(in.stamps, in.p_BinW, in.q_BtoW);
  ImuOptions o;  // CID-SIMS noise densities and random biases
  const SyntheticImu imu = synthesize_imu(r.fit.trajectory, in.stamps.front(), in.stamps.back(), o,
                                          Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 9.81, 5);
  std::vector<double> errs;
  const std::size_t per_window = 200;
  for (std::size_t s = 0; s + per_window < imu.samples.size(); s += per_window) {
    // The input pose nearest the window's start and end.
    auto nearest = [&](Timestamp t) {
      return std::min_element(in.stamps.begin(), in.stamps.end(),
                              [t](Timestamp a, Timestamp b) { return std::llabs(a - t) < std::llabs(b - t); }) -
             in.stamps.begin();
    };
    const auto i0 = nearest(imu.samples[s].t), i1 = nearest(imu.samples[s + per_window].t);
    if (std::llabs(in.stamps[i0] - imu.samples[s].t) > 2'000'000 || std::llabs(in.stamps[i1] - imu.samples[s + per_window].t) > 2'000'000)
      continue;
    // Start from the fitted state (mocap orientation noise of ~0.3 deg would tilt gravity by
    // 5 cm/s² and dominate), end against the raw input pose.
    Eigen::Matrix3d R = imu.states[s].R_ItoG;
    Eigen::Vector3d p = imu.states[s].p_IinG;
    Eigen::Vector3d v = imu.states[s].v_IinG;
    for (std::size_t k = s; k < s + per_window; ++k) {
      const double dt = ns_to_seconds(imu.samples[k + 1].t - imu.samples[k].t);
      const Eigen::Vector3d w = 0.5 * (imu.samples[k].gyro + imu.samples[k + 1].gyro) - imu.states[k].bg;
      const Eigen::Vector3d a0 = imu.samples[k].accel - imu.states[k].ba, a1 = imu.samples[k + 1].accel - imu.states[k].ba;
      const Eigen::Matrix3d R1 = R * exp_so3(w * dt);
      const Eigen::Vector3d acc = 0.5 * (R * a0 + R1 * a1) + Eigen::Vector3d(0, 0, -9.81);
      p += v * dt + 0.5 * acc * dt * dt;
      v += acc * dt;
      R = R1;
    }
    const double e = (p - in.p_BinW[i1]).norm();
    errs.push_back(e);
    r.max_err = std::max(r.max_err, e);
    r.max_rot_deg = std::max(r.max_rot_deg, log_so3(R.transpose() * in.q_BtoW[i1].normalized().toRotationMatrix()).norm() * 180 / M_PI);
  }
  std::sort(errs.begin(), errs.end());
  r.windows = static_cast<int>(errs.size());
  if (!errs.empty()) r.median_err = errs[errs.size() / 2];
  return r;
}

void check(const std::string& rel, double max_fit_rms, double max_median, double max_err) {
  const std::string file = std::string(PGDVIO_SHARED_DATA) + "/" + rel;
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "fixture missing: " << file;
  const Result r = evaluate(file);
  std::cout << rel << ": fit rms " << r.fit.rms_position * 1000 << " mm (max " << r.fit.max_position * 1000
            << "), rot rms " << r.fit.rms_rotation_deg << " deg (max " << r.fit.max_rotation_deg << "); 1 s windows "
            << r.windows << ": median " << r.median_err * 1000 << " mm, max " << r.max_err * 1000 << " mm, rot max "
            << r.max_rot_deg << " deg\n";
  EXPECT_GT(r.windows, 5);
  EXPECT_LT(r.fit.rms_position, max_fit_rms);
  EXPECT_LT(r.median_err, max_median);
  EXPECT_LT(r.max_err, max_err);
}

// Bounds of docs/simulator.md: fit RMS < 1 mm; after 1 s of integration median < 3 mm, max < 8 mm.
TEST(SimulateImu, FollowsTumFr1DeskGroundTruth) { check("tum_fr1_desk_9frames/groundtruth.txt", 1e-3, 3e-3, 8e-3); }
TEST(SimulateImu, FollowsTumFr1XyzGroundTruth) { check("trajectories/evo/freiburg1_xyz-groundtruth.txt", 1e-3, 3e-3, 8e-3); }
TEST(SimulateImu, FollowsTumFr2DeskGroundTruth) { check("trajectories/evo/fr2_desk_groundtruth.txt", 1e-3, 3e-3, 8e-3); }

}  // namespace
}  // namespace pgdvio::sim
