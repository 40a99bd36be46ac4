#include "pgdvio/suite/results.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pgdvio/suite/run_task.hpp"

namespace pgdvio::suite {
namespace {

using nlohmann::json;

std::vector<Column> columns_of(const Plan& plan) {
  std::vector<Column> cols;
  for (const std::string& mode : plan.modes)
    for (std::size_t v = 0; v < plan.variants.size(); ++v) {
      const std::string var = plan.variants[v].label();
      cols.push_back({mode, v, var.empty() ? mode : mode + " (" + var + ")"});
    }
  return cols;
}

std::size_t column_of(const Plan& plan, const RunSpec& run) {
  const auto m = std::find(plan.modes.begin(), plan.modes.end(), run.mode) - plan.modes.begin();
  return static_cast<std::size_t>(m) * plan.variants.size() + run.variant;
}

void add_run(const json& res, Cell& cell, std::vector<double>& lengths) {
  const std::string status = res["status"];
  if (res.contains("length_m")) lengths.push_back(res["length_m"]);
  if (status == "error") {
    ++cell.errors;
    return;
  }
  if (res.contains("timing")) {
    cell.mean_ms.push_back(res["timing"]["mean_ms"]);
    cell.p99_ms.push_back(res["timing"]["p99_ms"]);
    cell.rtf.push_back(res["timing"]["real_time_factor"]);
  }
  if (status == "ok") {
    cell.rmse_ok.push_back(res["ate"]["rmse_m"]);
  } else {
    ++cell.failed;
  }
}

json optional_number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

}  // namespace

double median_of(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::optional<double> Cell::median_rmse() const {
  if (rmse_ok.empty()) return std::nullopt;
  return median_of(rmse_ok);
}

Results collect_results(const Plan& plan) {
  Results r;
  r.suite = plan.suite_name;
  r.rows = plan.rows;
  r.columns = columns_of(plan);
  r.evaluation = plan.evaluation;
  r.cells.assign(r.rows.size(), std::vector<Cell>(r.columns.size()));
  std::vector<std::vector<double>> lengths(r.rows.size());
  for (const RunSpec& run : plan.runs) {
    Cell& cell = r.cells[run.row][column_of(plan, run)];
    ++cell.runs;
    const std::optional<json> res = finished_result(run);
    if (!res) {
      ++cell.missing;
      r.runs.push_back({{"id", run.id}, {"status", "missing"}});
      continue;
    }
    add_run(*res, cell, lengths[run.row]);
    r.runs.push_back(*res);
  }
  for (const auto& l : lengths) r.row_length_m.push_back(median_of(l));
  return r;
}

json results_json(const Results& r) {
  json j;
  j["suite"] = r.suite;
  j["evaluation"] = {{"align", r.evaluation.align}, {"max_dt", r.evaluation.max_dt},
                     {"min_completeness", r.evaluation.min_completeness}, {"max_drift_m", r.evaluation.max_drift_m}};
  for (const Column& c : r.columns) j["columns"].push_back({{"mode", c.mode}, {"variant", c.variant}, {"label", c.label}});
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    json row = {{"name", r.rows[i]}, {"length_m", optional_number(r.row_length_m[i])}};
    for (const Cell& c : r.cells[i]) {
      const std::optional<double> m = c.median_rmse();
      row["cells"].push_back({{"median_rmse_m", m ? json(*m) : json(nullptr)}, {"rmse_ok_m", c.rmse_ok},
                              {"runs", c.runs}, {"failed", c.failed}, {"errors", c.errors}, {"missing", c.missing},
                              {"mean_ms", optional_number(median_of(c.mean_ms))},
                              {"p99_ms", optional_number(median_of(c.p99_ms))},
                              {"real_time_factor", optional_number(median_of(c.rtf))}});
    }
    j["rows"].push_back(row);
  }
  j["runs"] = r.runs;
  return j;
}

}  // namespace pgdvio::suite
