// Reading a run folder for the report, and evaluating it with src/eval (the same association,
// alignment and error definitions as `pgdvio eval` and `pgdvio eval-map`).
#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "pgdvio/core/error.hpp"
#include "run_data.hpp"

namespace pgdvio::report_detail {
namespace {

namespace fs = std::filesystem;

nlohmann::json read_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), 0, "cannot read");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string(), 0, std::string("not valid JSON: ") + e.what());
  }
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The ground truth's evaluation, and the plane map's against the true planes in that frame.
void evaluate(RunData& run, const ReportOptions& options) {
  TrajectoryEvalOptions eo;
  eo.align = options.align;
  eo.max_dt = options.max_dt;
  TrajectoryEvalOutcome outcome = evaluate_trajectory(*run.gt, run.est, eo);
  if (!outcome.result) {
    run.eval_failure = outcome.failure;
    return;
  }
  run.eval = std::move(outcome.result);
  run.alignment = run.eval->alignment;
  if (!run.true_planes.empty() && !run.planes.empty())
    run.plane_eval = evaluate_plane_map(run.true_planes, transform_planes(run.planes, run.alignment),
                                        PlaneMapEvalOptions{});
}

}  // namespace

RunData load_run(const ReportSources& sources, const ReportOptions& options) {
  RunData run;
  run.sources = sources;
  const fs::path& dir = sources.run_dir;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir.string(), 0, "not a run folder");
  run.est = read_trajectory(dir / "trajectory.tum");
  run.summary = read_json(dir / "summary.json");
  if (fs::exists(dir / "planes.json", ec)) run.planes = read_estimated_planes(dir / "planes.json");
  if (fs::exists(dir / "timings.txt", ec)) run.frames = read_frame_log(dir / "timings.txt");
  if (fs::exists(dir / "config.yaml", ec)) run.config_yaml = read_text(dir / "config.yaml");
  if (!sources.planes_gt.empty()) run.true_planes = read_true_planes(sources.planes_gt);
  if (!sources.gt.empty()) {
    TrajectoryReadOptions ro;
    ro.keep_first_duplicate = true;  // as `pgdvio eval` does for TUM's own fr2/desk ground truth
    run.gt = read_trajectory(sources.gt, ro);
    evaluate(run, options);
  }
  return run;
}

double run_seconds(const RunData& run, Timestamp t) {
  return run.est.empty() ? 0.0 : ns_to_seconds(t - run.est.stamps.front());
}

}  // namespace pgdvio::report_detail

namespace pgdvio {

std::filesystem::path find_ground_truth(const std::filesystem::path& run_dir) {
  std::error_code ec;
  const std::filesystem::path summary = run_dir / "summary.json";
  if (!std::filesystem::exists(summary, ec)) return {};
  const nlohmann::json s = report_detail::read_json(summary);
  if (!s.contains("dataset") || !s["dataset"].is_string()) return {};
  const std::filesystem::path dataset = s["dataset"].get<std::string>();
  if (!std::filesystem::is_directory(dataset, ec)) return {};
  for (const char* name : {"groundtruth.txt", "pose.txt"})
    if (std::filesystem::is_regular_file(dataset / name, ec)) return dataset / name;
  return {};
}

}  // namespace pgdvio
