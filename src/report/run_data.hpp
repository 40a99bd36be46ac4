#pragma once
// Internal to pgdvio_report: a run's files as read, and the evaluation against ground truth, from
// which report_data.cpp and report_summary.cpp build the page's JSON.
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "pgdvio/eval/plane_map_eval.hpp"
#include "pgdvio/eval/trajectory_eval.hpp"
#include "pgdvio/io/trajectory.hpp"
#include "pgdvio/report/frame_log.hpp"
#include "pgdvio/report/report.hpp"

namespace pgdvio::report_detail {

struct RunData {
  ReportSources sources;
  Trajectory est;                        ///< trajectory.tum
  nlohmann::json summary;                ///< summary.json
  std::vector<EstimatedPlane> planes;    ///< planes.json (empty when absent)
  std::vector<FrameLogRecord> frames;       ///< timings.txt (empty when absent)
  std::string config_yaml;               ///< config.yaml (empty when absent)
  std::optional<Trajectory> gt;
  std::vector<TruePlane> true_planes;    ///< planes_gt.json (empty when absent)
  std::optional<TrajectoryEvalResult> eval;  ///< when the ground truth associates
  std::string eval_failure;              ///< why there is no eval despite a ground truth
  /// Estimate world → ground-truth world (identity without an evaluation); the 3D view shows
  /// everything in the ground truth's frame.
  Similarity3 alignment;
  std::optional<PlaneMapEvalResult> plane_eval;  ///< with planes_gt and an evaluation
};

/// Reads every file and evaluates. Throws InputError for a missing required file.
RunData load_run(const ReportSources& sources, const ReportOptions& options);

/// The page's data: paths, planes, drift marks and plot series (report_data.cpp).
nlohmann::json view_json(const RunData& run, const ReportOptions& options, ReportStats& stats);

/// The summary table's rows and the configuration text (report_summary.cpp).
nlohmann::json summary_json(const RunData& run);

/// Seconds since the run's first pose (the time axis of every plot).
double run_seconds(const RunData& run, Timestamp t);

}  // namespace pgdvio::report_detail
