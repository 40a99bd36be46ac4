// The summary table: what a reader of a paper's Table I wants to see first (ATE, path length,
// real-time factor), then the counts and the effective configuration. Values come from
// summary.json as `pgdvio run` wrote it and from src/eval; nothing is recomputed here.
#include <fmt/format.h>

#include "run_data.hpp"

namespace pgdvio::report_detail {
namespace {

using nlohmann::json;

double path_length(const std::vector<Vec3>& p) {
  double s = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) s += (p[i] - p[i - 1]).norm();
  return s;
}

/// A number at a JSON pointer of summary.json, or nullptr when the run did not write it.
const json* at(const json& j, const char* pointer) {
  const json::json_pointer ptr(pointer);
  return j.contains(ptr) ? &j.at(ptr) : nullptr;
}

struct Section {
  json rows = json::array();
  void add(const std::string& label, const std::string& value) { rows.push_back({label, value}); }
  /// A summary.json value, formatted, when present.
  void add_from(const json& s, const std::string& label, const char* pointer, const char* format) {
    if (const json* v = at(s, pointer); v && v->is_number()) add(label, fmt::format(fmt::runtime(format), v->get<double>()));
  }
};

json run_section(const RunData& run) {
  const json& s = run.summary;
  Section sec;
  sec.add("run folder", run.sources.run_dir.string());
  sec.add("dataset", s.value("dataset", std::string("?")) + " (" + s.value("dataset_kind", std::string("?")) + ")");
  sec.add("mode", s.value("mode", std::string("?")));
  sec.add("frames", fmt::format("{} received, {} processed, {} before initialization", s.value("frames", 0L),
                                s.value("frames_processed", 0L), s.value("frames_before_init", 0L)));
  sec.add("poses", fmt::format("{}", run.est.size()));
  sec.add_from(s, "data duration", "/data_duration_s", "{:.1f} s");
  sec.add_from(s, "wall time", "/wall_time_s", "{:.1f} s");
  sec.add_from(s, "real-time factor", "/real_time_factor", "{:.2f}x");
  if (const json* v = at(s, "/health/visual_update_share"); v && v->is_number())
    sec.add("frames with a visual update", fmt::format("{:.1f} %", 100.0 * v->get<double>()));
  return sec.rows;
}

json accuracy_section(const RunData& run) {
  Section sec;
  std::vector<Vec3> est_p(run.est.p_BinW.begin(), run.est.p_BinW.end());
  sec.add("estimated path length", fmt::format("{:.2f} m", path_length(est_p)));
  if (!run.gt) {
    sec.add("ground truth", "none given (--gt)");
    return sec.rows;
  }
  sec.add("ground truth", run.sources.gt.string());
  if (!run.eval) {
    sec.add("ATE", "not evaluated: " + run.eval_failure);
    return sec.rows;
  }
  const TrajectoryEvalResult& e = *run.eval;
  const double length = path_length(e.gt_positions);
  sec.add("true path length (associated poses)", fmt::format("{:.2f} m", length));
  sec.add("ATE RMSE translation", fmt::format("{:.4f} m ({:.2f} % of the path)", e.translation.rmse,
                                              length > 0 ? 100.0 * e.translation.rmse / length : 0.0));
  sec.add("ATE translation mean / median / max",
          fmt::format("{:.4f} / {:.4f} / {:.4f} m", e.translation.mean, e.translation.median, e.translation.max));
  sec.add("ATE RMSE rotation", fmt::format("{:.3f} deg", e.rotation_deg.rmse));
  sec.add("RPE translation / rotation (1 frame)",
          fmt::format("{:.5f} m / {:.4f} deg", e.rpe_translation.rmse, e.rpe_rotation_deg.rmse));
  sec.add("alignment", fmt::format("{} on {} of {} associated poses, scale {:.5f}", e.alignment.s == 1.0 ? "rigid" : "similarity",
                                   e.aligned_on, e.pairs, e.alignment.s));
  return sec.rows;
}

json timing_section(const RunData& run) {
  Section sec;
  const json* t = at(run.summary, "/timings_ms");
  if (!t) return sec.rows;
  for (const char* stage : {"total", "total_cpu", "tracking", "propagation", "update", "planes", "drift", "marginalization"}) {
    if (!t->contains(stage)) continue;
    const json& h = (*t)[stage];
    if (h.value("max", 0.0) <= 0.0) continue;  // a stage of another mode
    sec.add(std::string(stage) + " (mean / p50 / p99 / max)",
            fmt::format("{:.2f} / {:.2f} / {:.2f} / {:.2f} ms", h.value("mean", 0.0), h.value("p50", 0.0),
                        h.value("p99", 0.0), h.value("max", 0.0)));
  }
  return sec.rows;
}

json map_section(const RunData& run) {
  const json& s = run.summary;
  Section sec;
  const json landmarks = s.value("landmarks", json::object());
  for (const auto& [key, value] : landmarks.items())
    if (value.is_number()) sec.add(key, fmt::format("{}", value.get<long>()));
  if (const json* d = at(s, "/drift")) {
    sec.add("drift detections", fmt::format("{} of {} attempts", d->value("accepted", 0L), d->value("attempts", 0L)));
  }
  if (run.plane_eval) {
    const PlaneMapEvalResult& m = *run.plane_eval;
    sec.add("true planes covered", fmt::format("{} of {}", m.covered_planes, m.planes.size()));
    sec.add("ghost planes (revisits)", fmt::format("{} ({})", m.ghosts, m.revisit_ghosts));
    sec.add("map planes covering no true plane", fmt::format("{}", m.unmatched_ids.size()));
    sec.add("median normal / offset error", fmt::format("{:.2f} deg / {:.3f} m", m.median_angle_deg, m.median_offset));
  }
  return sec.rows;
}

}  // namespace

json summary_json(const RunData& run) {
  json out = json::array();
  out.push_back({{"title", "Run"}, {"rows", run_section(run)}});
  out.push_back({{"title", "Accuracy"}, {"rows", accuracy_section(run)}});
  out.push_back({{"title", "Time per frame"}, {"rows", timing_section(run)}});
  out.push_back({{"title", "Landmarks and map"}, {"rows", map_section(run)}});
  return out;
}

}  // namespace pgdvio::report_detail
