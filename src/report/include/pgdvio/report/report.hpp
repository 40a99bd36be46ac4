#pragma once
// `pgdvio report`: one self-contained HTML file of a run (docs/report.md). It holds the page code
// (three.js, uPlot and the report's own, compiled into this library) and the run's data as JSON,
// so it opens offline from a file:// URL: the 3D view of the estimated and true trajectories and
// the plane map, the error, timing and tracking plots, and a summary table.
#include <cstddef>
#include <filesystem>
#include <string>

namespace pgdvio {

/// What to read. Only run_dir is required; empty paths are left out of the report.
struct ReportSources {
  std::filesystem::path run_dir;    ///< a `pgdvio run` output folder
  std::filesystem::path gt;         ///< ground-truth trajectory (TUM or EuRoC csv)
  std::filesystem::path planes_gt;  ///< the simulator's planes_gt.json
};

struct ReportOptions {
  /// Trajectory alignment before the error and the 3D view (as `pgdvio eval --align`).
  std::string align = "se3";
  /// Largest stamp difference of an associated pose pair, s.
  double max_dt = 0.01;
  /// Most poses drawn per path in the 3D view; longer paths keep every k-th pose. 20,000 keeps
  /// every pose of the whole corridor-loop (8,128) and draws 11 minutes at 30 Hz in full.
  int max_path_points = 20000;
  /// Most samples per plotted time series; longer series keep each bucket's min and max, so
  /// spikes survive. 10,000 is about 5 samples per pixel of a wide plot.
  int max_series_points = 10000;
  /// Decimals of positions in the file, m (4: 0.1 mm, below any error worth seeing).
  int position_decimals = 4;

  template <class V>
  void visit(V& v) {
    v("align", align, "trajectory alignment: se3 | sim3 | posyaw | origin | none");
    v("max_dt", max_dt, "largest stamp difference of an associated pose pair, s");
    v("max_path_points", max_path_points, "most poses drawn per path in the 3D view");
    v("max_series_points", max_series_points, "most samples per plotted time series (min/max kept)");
    v("position_decimals", position_decimals, "decimals of positions in the file, m");
  }
};

/// What went into a written report.
struct ReportStats {
  std::size_t bytes = 0;           ///< size of the HTML file
  std::size_t poses = 0;           ///< poses in trajectory.tum
  std::size_t poses_drawn = 0;     ///< of them in the 3D view
  std::size_t frames = 0;          ///< rows of timings.txt (0 when absent)
  std::size_t frames_plotted = 0;  ///< samples per timing series in the plots
  std::size_t planes = 0;          ///< plane landmarks drawn
  bool has_ground_truth = false;
  std::string ground_truth;        ///< the ground-truth file used, empty when none
};

/// Reads the run (trajectory.tum and summary.json required; planes.json, timings.txt and
/// config.yaml when present), evaluates it against the ground truth when given, and writes the
/// HTML to `out` (through a temporary file, so it appears whole or not at all). Throws
/// InputError naming the file for unreadable input or an unwritable output.
ReportStats write_report(const ReportSources& sources, const ReportOptions& options,
                         const std::filesystem::path& out);

/// The ground truth beside the dataset a run names in summary.json (its folder's groundtruth.txt
/// or pose.txt), or an empty path. `pgdvio report` uses it when no --gt is given.
std::filesystem::path find_ground_truth(const std::filesystem::path& run_dir);

}  // namespace pgdvio
