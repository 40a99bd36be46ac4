#include "pgdvio/run_summary.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "pgdvio/core/so3.hpp"
#include "pgdvio/estimator/drift_stage.hpp"
#include "pgdvio/estimator/health_monitor.hpp"

namespace pgdvio {
namespace {

nlohmann::json stats_of(const TimingHistogram& h) {
  // p50/p99 to the histogram's resolution (timing_stats.hpp); mean and max exact.
  return nlohmann::json{{"mean", h.mean()}, {"p50", h.quantile(0.5)}, {"p99", h.quantile(0.99)}, {"max", h.max()}};
}

nlohmann::json timings_json(const TimingStats& t) {
  return nlohmann::json{{"propagation", stats_of(t.propagation)}, {"tracking", stats_of(t.tracking)},
                        {"update", stats_of(t.update)},           {"marginalization", stats_of(t.marginalization)},
                        {"planes", stats_of(t.planes)},           {"drift", stats_of(t.drift)},
                        {"total", stats_of(t.total)},             {"total_cpu", stats_of(t.cpu_total)}};
}

/// stats_of with the count and the 10th and 90th percentiles (distributions, not stage times).
nlohmann::json histogram_json(const TimingHistogram& h) {
  nlohmann::json j = stats_of(h);
  j["count"] = h.count();
  j["p10"] = h.quantile(0.1);
  j["p90"] = h.quantile(0.9);
  return j;
}

/// How much of the run had visual updates, and how the gated point measurements fared.
nlohmann::json health_json(const HealthStats& h, const EstimatorStats& s, const PointNoise& noise) {
  const long processed = s.frames_processed;
  return {{"frames_with_visual_update", h.frames_with_visual_update},
          {"visual_update_share", processed > 0 ? double(h.frames_with_visual_update) / double(processed) : 0.0},
          {"imu_only", {{"stretches", h.imu_only_stretches},
                        {"longest_s", h.imu_only_longest_s},
                        {"total_s", h.imu_only_total_s}}},
          {"chi2_per_dof", {{"accepted", histogram_json(h.chi2_accepted)},
                            {"rejected", histogram_json(h.chi2_rejected)}}},
          {"point_noise", {{"pixel_sigma_px", noise.pixel_sigma}, {"depth_sigma_scale", noise.depth_scale}}}};
}

/// summary.json `health` additions (docs/robustness.md): where tracking was lost and restarted,
/// and the stretches in which the covariance or χ² checks found the filter degraded.
void add_recovery_health(nlohmann::json& health, const Estimator& est) {
  const HealthStats& h = est.health();
  const HealthMonitor& m = est.health_monitor();
  nlohmann::json lost = nlohmann::json::array();
  for (const auto& [from, to] : h.lost_intervals) lost.push_back({from, to});
  nlohmann::json deg = nlohmann::json::array();
  for (const HealthRecord& r : m.records())
    deg.push_back({{"kind", r.kind}, {"t_begin", r.t_begin}, {"t_end", r.t_end}, {"worst", r.worst}});
  health["lost_intervals"] = lost;
  health["reinitializations"] = h.reinitializations;
  health["frames_dead_reckoned"] = h.frames_dead_reckoned;
  health["degradations"] = deg;
  health["degradations_not_listed"] = m.records_dropped();
  health["covariance_checks"] = {{"count", m.covariance_checks()}, {"cpu_ms_total", m.covariance_check_ms()}};
}

/// The calibration at the end of the run next to the one it started from.
nlohmann::json calibration_json(const State& st, const SensorCalibration& c0) {
  const Eigen::Quaterniond q(st.R_ItoC()), q0(c0.R_ItoC);
  const double rot_change_deg = log_so3(st.R_ItoC() * c0.R_ItoC.transpose()).norm() * 180.0 / M_PI;
  return nlohmann::json{
      {"time_offset_s", st.time_offset()},
      {"time_offset_initial_s", ns_to_seconds(c0.time_offset)},
      {"p_IinC", {st.p_IinC().x(), st.p_IinC().y(), st.p_IinC().z()}},
      {"p_IinC_initial", {c0.p_IinC.x(), c0.p_IinC.y(), c0.p_IinC.z()}},
      {"q_ItoC_xyzw", {q.x(), q.y(), q.z(), q.w()}},
      {"R_ItoC_change_deg", rot_change_deg},
      {"intrinsics", {st.camera().fx, st.camera().fy, st.camera().cx, st.camera().cy}},
      {"depth_scale", st.depth_scale()}};
}

/// summary.json's `drift` (full mode): every applied detection with how much it moved the current
/// pose, what Algorithm 1's checks turned away, and the stage's time on the frames it ran.
nlohmann::json drift_json(const DriftLog& log) {
  nlohmann::json detections = nlohmann::json::array();
  for (const DriftRecord& d : log.detections) {
    nlohmann::json pairs = nlohmann::json::array();
    for (const auto& [l, g] : d.pairs) pairs.push_back({l, g});
    detections.push_back({{"t", ns_to_seconds(d.t)},
                          {"pairs", pairs},
                          {"correction", {{"translation_m", d.translation_m}, {"rotation_deg", d.rotation_deg}}}});
  }
  nlohmann::json correction_gated = nlohmann::json::array();
  for (const auto& [t, m2] : log.correction_gated) correction_gated.push_back({{"t", ns_to_seconds(t)}, {"mahalanobis2", m2}});
  const DriftCheckCounts& c = log.checks;
  return nlohmann::json{{"detections", detections},
                        {"attempts", c.attempts},
                        {"accepted", c.accepted},
                        {"checks_rejected",
                         {{"too_few_local", c.too_few_local},
                          {"no_candidates", c.no_candidates},
                          {"matcher_empty", c.matcher_empty},
                          {"overlap", c.overlap},
                          {"binary", c.binary},
                          {"unconstrained", c.unconstrained}}},
                        {"degenerate_patches", c.degenerate_patches},
                        {"curved_facets", c.curved_facets},
                        {"pairs_unusable", log.pairs_unusable},
                        {"update_gated", log.gated},
                        {"correction_gated", correction_gated},
                        {"curved_planes_left_out", log.curved_planes},
                        {"duplicates_merged", log.duplicates_merged},
                        {"ms", {{"mean", log.ms.mean()}, {"p50", log.ms.quantile(0.5)}, {"p99", log.ms.quantile(0.99)}}}};
}

}  // namespace

nlohmann::json run_summary(const Odometry& odometry, const RunSummaryInfo& info) {
  const Estimator& est = odometry.estimator();
  const EstimatorStats& s = est.stats();
  // No state while the filter re-initializes after tracking was lost (the run may end there).
  const State* st = est.state();
  const double data = info.data_duration_s, wall = info.wall_time_s;
  nlohmann::json summary = {
      {"dataset", info.dataset},
      {"dataset_kind", info.dataset_kind},
      {"mode", odometry.options().mode},
      {"output_frame", info.imu_frame ? "imu" : "camera"},
      {"output_clock", info.imu_clock ? "imu" : "camera"},
      {"frames", s.frames},
      {"frames_processed", s.frames_processed},
      {"frames_before_init", s.frames_before_init},
      {"imu_samples", s.imu_samples},
      {"poses", info.poses},
      {"data_duration_s", data},
      {"wall_time_s", wall},
      {"real_time_factor", wall > 0 ? data / wall : 0.0},
      {"timings_ms", timings_json(est.timings())},
      {"landmarks",
       {{"msckf_features", s.points_msckf},
        {"slam_points_added", s.points_slam},
        {"slam_points_final", st ? st->points().size() : 0},
        {"slam_updates", s.slam_updates},
        {"slam_out_of_view", s.slam_out_of_view},
        {"slam_biased", s.slam_biased},
        {"updates_rejected", s.updates_rejected},
        {"no_triangulation", s.no_triangulation},
        {"planes_extracted", s.planes_extracted},
        {"plane_updates", s.plane_updates},
        {"plane_updates_rejected", s.plane_updates_rejected},
        {"planes_added", s.planes_added},
        {"planes_marginalized", s.planes_marginalized},
        {"planes_final", st ? st->planes().size() : 0}}},
      {"observations",
       {{"total", s.observations},
        {"with_depth", s.depth_valid},
        {"depth_missing", s.depth_missing},
        {"depth_out_of_range", s.depth_out_of_range},
        {"depth_discontinuous", s.depth_discontinuous}}},
      {"warnings", s.warnings},
      {"health", health_json(est.health(), s, est.point_noise())},
      {"calibration_estimate", st ? calibration_json(*st, odometry.calibration()) : nlohmann::json()},
  };
  if (info.input) {
    const InputReport& r = *info.input;
    summary["input"] = {{"imu_rate_hz_measured", r.imu_rate_measured}, {"imu_rate_hz_configured", r.imu_rate_configured}};
    for (const auto& [kind, n] : r.warnings) summary["warnings"][kind] = n;
  }
  add_recovery_health(summary["health"], est);
  if (const DriftLog* drift = est.drift_log()) {
    summary["drift"] = drift_json(*drift);
    summary["landmarks"]["planes_merged"] = s.planes_merged;
  }
  return summary;
}

}  // namespace pgdvio
