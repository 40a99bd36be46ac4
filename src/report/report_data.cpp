// The page's data: what the 3D view and the plots draw, in the ground truth's frame when there is
// one, thinned as ReportOptions says (docs/report.md, "Large runs").
#include <algorithm>
#include <cmath>

#include "pgdvio/report/decimate.hpp"
#include "run_data.hpp"

namespace pgdvio::report_detail {
namespace {

using nlohmann::json;

double rounded(double v, int decimals) {
  if (!std::isfinite(v)) return v;
  const double s = std::pow(10.0, decimals);
  return std::round(v * s) / s;
}

/// NaN as null: JSON has no NaN, and uPlot draws null as a gap.
json number_or_null(double v, int decimals) { return std::isfinite(v) ? json(rounded(v, decimals)) : json(); }

void append_point(json& flat, const Vec3& p, int decimals) {
  for (int k = 0; k < 3; ++k) flat.push_back(rounded(p[k], decimals));
}

/// A path as {"t": [s], "p": [x0, y0, z0, x1, ...]} through `to_view`, every k-th pose.
template <class ToView>
json path_json(const RunData& run, const Trajectory& traj, const ReportOptions& o, ToView to_view,
               std::size_t* drawn) {
  const auto idx = stride_indices(traj.size(), static_cast<std::size_t>(o.max_path_points));
  json t = json::array(), p = json::array();
  for (std::size_t i : idx) {
    t.push_back(rounded(run_seconds(run, traj.stamps[i]), 3));
    append_point(p, to_view(traj.p_BinW[i]), o.position_decimals);
  }
  if (drawn) *drawn = idx.size();
  return {{"t", t}, {"p", p}};
}

json planes_json(const RunData& run, const ReportOptions& o) {
  json out = json::array();
  for (const EstimatedPlane& pl : transform_planes(run.planes, run.alignment)) {
    json outline = json::array();
    for (const Vec3& c : pl.outline) append_point(outline, c, o.position_decimals);
    out.push_back({{"id", pl.id},
                   {"n", {rounded(pl.n.x(), 4), rounded(pl.n.y(), 4), rounded(pl.n.z(), 4)}},
                   {"outline", outline},
                   {"in_state", pl.in_state},
                   {"merged_into", pl.merged_into}});
  }
  return out;
}

json true_planes_json(const RunData& run, const ReportOptions& o) {
  json out = json::array();
  for (const TruePlane& tp : run.true_planes) {
    json polygon = json::array();
    for (const Vec3& c : tp.polygon) append_point(polygon, c, o.position_decimals);
    out.push_back({{"id", tp.id}, {"kind", tp.kind}, {"polygon", polygon}});
  }
  return out;
}

/// The estimated position at time t (nearest pose), in the view's frame.
Vec3 position_at(const RunData& run, double t_s) {
  const Timestamp t = run.est.stamps.front() + seconds_to_ns(t_s);
  auto it = std::lower_bound(run.est.stamps.begin(), run.est.stamps.end(), t);
  if (it == run.est.stamps.end()) --it;
  if (it != run.est.stamps.begin() && t - *(it - 1) < *it - t) --it;
  return run.alignment.apply(run.est.p_BinW[static_cast<std::size_t>(it - run.est.stamps.begin())]);
}

/// summary.json `drift.detections` placed on the path: where the pose was when each fired.
json drift_json(const RunData& run, const ReportOptions& o) {
  json out = json::array();
  if (!run.summary.contains("drift") || run.est.empty()) return out;
  for (const json& d : run.summary["drift"].value("detections", json::array())) {
    const double t_abs = d.value("t", 0.0);
    const double t = t_abs - ns_to_seconds(run.est.stamps.front());
    json p = json::array();
    append_point(p, position_at(run, t), o.position_decimals);
    const json c = d.value("correction", json::object());
    out.push_back({{"t", rounded(t, 3)},
                   {"p", p},
                   {"pairs", d.value("pairs", json::array())},
                   {"translation_m", c.value("translation_m", 0.0)},
                   {"rotation_deg", c.value("rotation_deg", 0.0)}});
  }
  return out;
}

json error_json(const RunData& run, const ReportOptions& o) {
  const TrajectoryEvalResult& e = *run.eval;
  const auto idx = min_max_indices(e.translation_errors, static_cast<std::size_t>(o.max_series_points));
  json t = json::array(), et = json::array(), er = json::array();
  for (std::size_t i : idx) {
    t.push_back(rounded(run_seconds(run, e.stamps[i]), 3));
    et.push_back(number_or_null(e.translation_errors[i], 5));
    er.push_back(number_or_null(e.rotation_errors_deg[i], 4));
  }
  return {{"t", t}, {"translation_m", et}, {"rotation_deg", er}};
}

json frames_json(const RunData& run, const ReportOptions& o, ReportStats& stats) {
  std::vector<double> total;
  for (const FrameLogRecord& r : run.frames) total.push_back(r.total_ms);
  const auto idx = min_max_indices(total, static_cast<std::size_t>(o.max_series_points));
  stats.frames_plotted = idx.size();
  json out = {{"t", json::array()}};
  auto series = [&](const char* name, auto get, int decimals) {
    json s = json::array();
    for (std::size_t i : idx) s.push_back(rounded(get(run.frames[i]), decimals));
    out[name] = std::move(s);
  };
  series("t", [&](const FrameLogRecord& r) { return run_seconds(run, r.t); }, 3);
  series("total", [](const FrameLogRecord& r) { return r.total_ms; }, 3);
  series("cpu_total", [](const FrameLogRecord& r) { return r.cpu_total_ms; }, 3);
  series("tracking", [](const FrameLogRecord& r) { return r.tracking_ms; }, 3);
  series("propagation", [](const FrameLogRecord& r) { return r.propagation_ms; }, 3);
  series("update", [](const FrameLogRecord& r) { return r.update_ms; }, 3);
  series("planes", [](const FrameLogRecord& r) { return r.planes_ms; }, 3);
  series("drift", [](const FrameLogRecord& r) { return r.drift_ms; }, 3);
  series("marginalization", [](const FrameLogRecord& r) { return r.marginalization_ms; }, 3);
  series("tracked_points", [](const FrameLogRecord& r) { return double(r.tracked_points); }, 0);
  series("slam_points", [](const FrameLogRecord& r) { return double(r.slam_points); }, 0);
  series("planes_in_state", [](const FrameLogRecord& r) { return double(r.planes_in_state); }, 0);
  return out;
}

}  // namespace

json view_json(const RunData& run, const ReportOptions& o, ReportStats& stats) {
  const auto to_view = [&](const Vec3& p) { return run.alignment.apply(p); };
  json v;
  v["frame"] = run.eval ? "ground truth (estimate aligned, " + o.align + ")" : "estimate";
  v["est"] = path_json(run, run.est, o, to_view, &stats.poses_drawn);
  v["gt"] = run.gt ? path_json(run, *run.gt, o, [](const Vec3& p) { return p; }, nullptr) : json();
  v["planes"] = planes_json(run, o);
  v["true_planes"] = true_planes_json(run, o);
  v["drift"] = drift_json(run, o);
  v["error"] = run.eval ? error_json(run, o) : json();
  v["frames"] = run.frames.empty() ? json() : frames_json(run, o, stats);
  v["decimation"] = {{"poses", run.est.size()},
                     {"poses_drawn", stats.poses_drawn},
                     {"frames", run.frames.size()},
                     {"frames_plotted", stats.frames_plotted},
                     {"max_path_points", o.max_path_points},
                     {"max_series_points", o.max_series_points}};
  stats.poses = run.est.size();
  stats.frames = run.frames.size();
  stats.planes = run.planes.size();
  return v;
}

}  // namespace pgdvio::report_detail
