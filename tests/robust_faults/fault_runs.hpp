#pragma once
// Runs the estimator (points mode) on a simulated sequence rendered in process and measures
// what docs/robustness.md promises for every injected fault: it keeps emitting poses, none is
// NaN, and the RMSE ATE (se3 alignment of the camera positions, as `pgdvio eval`) stays within
// 2x that of the clean run of the same seeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "pgdvio/estimator/estimator.hpp"
#include "pgdvio/eval/alignment.hpp"
#include "pgdvio/sim/simulation.hpp"
#include "pgdvio/sim/source.hpp"

namespace pgdvio::testing {

/// What one run gave.
struct FaultRun {
  double ate = 0.0;             ///< RMSE ATE after se3 alignment, m (inf if the alignment failed)
  long frames_delivered = 0;    ///< frames the source delivered
  long poses = 0;               ///< poses the estimator emitted
  bool all_finite = true;       ///< every pose finite
  double last_pose_gap_s = 0.0; ///< last delivered frame − last pose, s
  double longest_pose_gap_s = 0.0;  ///< longest time between consecutive poses, s
  EstimatorStats stats;
  HealthStats health;
  std::vector<HealthRecord> degradations;  ///< the health monitor's records
};

/// Sequences are short and small (320x240) so that the suite stays fast.
struct FaultRunSetup {
  double duration = 12.0;  ///< s of data
  int width = 320, height = 240;
  EstimatorOptions options;
};

inline double rmse_ate(const std::vector<Vec3>& est, const std::vector<Vec3>& truth) {
  const auto a = umeyama_alignment(est, truth, false);
  if (!a) return INFINITY;
  double s = 0.0;
  for (std::size_t i = 0; i < est.size(); ++i) s += (a->apply(est[i]) - truth[i]).squaredNorm();
  return std::sqrt(s / static_cast<double>(est.size()));
}

inline FaultRun run_faulty(const sim::Scene& scene, std::int64_t seed, const FaultRunSetup& setup = {}) {
  sim::SimulationOverrides o;
  o.seed = seed;
  o.duration = setup.duration;
  o.width = setup.width;
  o.height = setup.height;
  const sim::Simulation simulation(scene, o);
  sim::SimulatedSource source(simulation);
  std::map<Timestamp, Vec3> truth;  // frame stamp -> true camera position at its exposure
  for (std::size_t k = 0; k < simulation.frame_count(); ++k)
    truth[simulation.frame_stamp(k)] = simulation.camera_at_frame(k).p_CinG;
  Estimator est(setup.options, source.calibration());
  FaultRun r;
  std::vector<Vec3> e, g;
  Timestamp last_pose = 0;
  while (auto ev = source.next()) {
    if (std::holds_alternative<RgbdFrame>(*ev)) ++r.frames_delivered;
    for (const PoseEstimate& p : est.process(*ev)) {
      ++r.poses;
      if (last_pose > 0) r.longest_pose_gap_s = std::max(r.longest_pose_gap_s, ns_to_seconds(p.t - last_pose));
      last_pose = p.t;
      if (!p.p_CinG.allFinite() || !p.R_GtoC.allFinite()) {
        r.all_finite = false;
        continue;
      }
      e.push_back(p.p_CinG);
      g.push_back(truth.at(p.t));
    }
  }
  r.ate = e.size() >= 3 ? rmse_ate(e, g) : INFINITY;
  r.last_pose_gap_s = ns_to_seconds(simulation.frame_stamp(simulation.frame_count() - 1) - last_pose);
  r.stats = est.stats();
  r.health = est.health();
  r.degradations = est.health_monitor().records();
  return r;
}

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

/// The faulty runs of `seeds` against the clean runs of the same seeds: every faulty run keeps
/// running (poses up to the end, none NaN) and the median ATE is within `factor` of the clean one.
/// Returns the faulty runs for further checks.
inline std::vector<FaultRun> expect_survives(const char* name, const sim::Scene& clean, const sim::Scene& faulty,
                                             const std::vector<std::int64_t>& seeds = {1, 2, 3},
                                             const FaultRunSetup& setup = {}, double factor = 2.0) {
  std::vector<double> ate_clean, ate_fault;
  std::vector<FaultRun> runs;
  for (std::int64_t seed : seeds) {
    const FaultRun c = run_faulty(clean, seed, setup);
    const FaultRun f = run_faulty(faulty, seed, setup);
    std::printf("%s seed %ld: clean ATE %.4f m (%ld poses), faulty ATE %.4f m (%ld poses of %ld frames, "
                "%ld before init, %ld IMU gaps), longest IMU-only %.2f s, lost %zu, reinit %ld, degradations %zu/%zu:",
                name, static_cast<long>(seed), c.ate, c.poses, f.ate, f.poses, f.frames_delivered,
                f.stats.frames_before_init, f.stats.propagation_gaps, f.health.imu_only_longest_s,
                f.health.lost_intervals.size(), f.health.reinitializations, c.degradations.size(),
                f.degradations.size());
    for (const HealthRecord& d : f.degradations) std::printf(" %s %.2f-%.2f s", d.kind.c_str(), d.t_begin, d.t_end);
    std::printf("\n");
    EXPECT_TRUE(f.all_finite) << name << " seed " << seed;
    // Poses continue to the end of the sequence.
    EXPECT_LT(f.last_pose_gap_s, 0.5) << name << " seed " << seed;
    // Every frame after initialization gives a pose, but those a fault makes unusable (at most 10).
    EXPECT_GE(f.poses, f.frames_delivered - f.stats.frames_before_init - 10) << name << " seed " << seed;
    ate_clean.push_back(c.ate);
    ate_fault.push_back(f.ate);
    runs.push_back(f);
  }
  const double mc = median(ate_clean), mf = median(ate_fault);
  std::printf("%s: median ATE clean %.4f m, faulty %.4f m (ratio %.2f)\n", name, mc, mf, mf / mc);
  EXPECT_LE(mf, factor * mc) << name;
  return runs;
}

}  // namespace pgdvio::testing
