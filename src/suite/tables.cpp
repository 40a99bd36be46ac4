#include "pgdvio/suite/tables.hpp"

#include <fmt/format.h>

#include <cmath>

namespace pgdvio::suite {
namespace {

std::string header(const Results& r) {
  std::string h = "| Sequence | Length [m] |", rule = "|---|---:|";
  for (const Column& c : r.columns) {
    h += " " + c.label + " |";
    rule += "---:|";
  }
  return h + "\n" + rule + "\n";
}

std::string length_text(double m) { return std::isfinite(m) ? fmt::format("{:.2f}", m) : "-"; }

/// "(1/3 failed, 1 missing)" for a cell that has values beside failed or absent runs.
std::string partial_note(const Cell& c) {
  std::string note;
  auto add = [&note](std::size_t n, const char* what, std::size_t of) {
    if (n == 0) return;
    note += (note.empty() ? "" : ", ") + (of ? fmt::format("{}/{} {}", n, of, what) : fmt::format("{} {}", n, what));
  };
  add(c.failed, "failed", c.runs);
  add(c.errors, "error", 0);
  add(c.missing, "missing", 0);
  return note.empty() ? "" : " (" + note + ")";
}

}  // namespace

std::string accuracy_cell_text(const Cell& c) {
  if (const auto m = c.median_rmse()) return fmt::format("{:.3f}", *m) + partial_note(c);
  if (c.runs > 0 && c.failed == c.runs) return "/";
  if (c.errors > 0 && c.missing == 0 && c.failed + c.errors == c.runs) return fmt::format("error{}", partial_note(c));
  return fmt::format("-{}", partial_note(c));
}

std::string accuracy_table(const Results& r) {
  std::string out = header(r);
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    // Bold the best value as printed, so ties at the table's precision are all bold (as in the paper).
    std::string best;
    double best_v = INFINITY;
    for (const Cell& c : r.cells[i])
      if (const auto m = c.median_rmse()) {
        const std::string t = fmt::format("{:.3f}", *m);
        if (std::stod(t) < best_v) {
          best_v = std::stod(t);
          best = t;
        }
      }
    out += "| " + r.rows[i] + " | " + length_text(r.row_length_m[i]) + " |";
    for (const Cell& c : r.cells[i]) {
      const std::string t = accuracy_cell_text(c);
      const bool bold = !best.empty() && t.compare(0, best.size(), best) == 0 &&
                        (t.size() == best.size() || t[best.size()] == ' ');
      out += " " + (bold ? "**" + best + "**" + t.substr(best.size()) : t) + " |";
    }
    out += "\n";
  }
  return out;
}

std::string timing_table(const Results& r) {
  std::string out = header(r);
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    out += "| " + r.rows[i] + " | " + length_text(r.row_length_m[i]) + " |";
    for (const Cell& c : r.cells[i]) {
      if (c.mean_ms.empty()) {
        out += " - |";
        continue;
      }
      out += fmt::format(" {:.1f} / {:.1f} ms, {:.2f}x |", median_of(c.mean_ms), median_of(c.p99_ms), median_of(c.rtf));
    }
    out += "\n";
  }
  return out;
}

std::string failure_list(const Results& r) {
  std::string out;
  for (const nlohmann::json& run : r.runs) {
    const std::string status = run.value("status", "missing");
    if (status == "ok") continue;
    out += fmt::format("- `{}`: {}{}\n", run.value("id", "?"), status,
                       run.contains("reason") ? ": " + run["reason"].get<std::string>() : "");
  }
  return out;
}

std::string tables_markdown(const Results& r) {
  std::size_t runs = 0;
  for (const auto& row : r.cells)
    for (const Cell& c : row) runs += c.runs;
  const EvaluationSpec& e = r.evaluation;
  std::string out = fmt::format("# Bench: {}\n\n", r.suite);
  out += fmt::format(
      "RMSE ATE [m] after {} alignment, median over seeds ({} runs). \"/\": failed in every seed, a failure "
      "being an estimate that covers under {:.0f} % of the sequence or drifts more than {:g} m (or a run that "
      "did not finish); a cell with some failed seeds gives the median of the others and the count. Best "
      "value per row in bold.\n\n",
      e.align, runs, 100.0 * e.min_completeness, e.max_drift_m);
  out += accuracy_table(r);
  out += "\nTime per frame (summary.json `timings_ms.total`): median over seeds of the mean and the p99, and of "
         "the real-time factor.\n\n";
  out += timing_table(r);
  const std::string failures = failure_list(r);
  if (!failures.empty()) out += "\nRuns that failed or have no result:\n\n" + failures;
  return out;
}

}  // namespace pgdvio::suite
