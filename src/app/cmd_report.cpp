// `pgdvio report`: the self-contained HTML report of a run folder (docs/report.md).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "command.hpp"
#include "output_guard.hpp"
#include "pgdvio/report/report.hpp"

namespace pgdvio::app {
namespace {

struct ReportArgs {
  std::string run, gt, planes_gt, out;
  bool no_gt = false;
  ReportOptions options;
};

/// The dataset's own files when none are named: run's output names its dataset in summary.json.
void fill_defaults(ReportArgs& a, ReportSources& s) {
  namespace fs = std::filesystem;
  if (a.gt.empty() && !a.no_gt) {
    s.gt = find_ground_truth(s.run_dir);
    if (!s.gt.empty()) std::fprintf(stderr, "ground truth: %s (the run's dataset; --gt overrides)\n", s.gt.c_str());
  }
  if (a.planes_gt.empty() && !s.gt.empty() && a.gt.empty()) {
    const fs::path planes = s.gt.parent_path() / "planes_gt.json";
    std::error_code ec;
    if (fs::is_regular_file(planes, ec)) s.planes_gt = planes;
  }
}

int run_report(ReportArgs& a) {
  ReportSources s{a.run, a.gt, a.planes_gt};
  fill_defaults(a, s);
  OutputGuard guard;
  guard.track(a.out);
  const ReportStats st = write_report(s, a.options, a.out);
  guard.commit();
  std::fprintf(stderr, "wrote %s (%.1f MB): %zu poses (%zu drawn), %zu frames (%zu plotted), %zu planes%s\n",
               a.out.c_str(), st.bytes / 1e6, st.poses, st.poses_drawn, st.frames, st.frames_plotted, st.planes,
               st.has_ground_truth ? "" : ", no ground truth");
  return 0;
}

}  // namespace

Command make_report_command(CLI::App& parent) {
  auto args = std::make_shared<ReportArgs>();
  Command c;
  c.app = parent.add_subcommand("report", "Write a self-contained HTML report of a run (3D view, plots, summary)");
  c.app->add_option("--run", args->run, "output folder of pgdvio run")->required()->check(CLI::ExistingDirectory);
  c.app->add_option("--gt", args->gt,
                    "ground-truth trajectory (TUM or EuRoC csv); default: the run's dataset's groundtruth.txt")
      ->check(CLI::ExistingFile);
  c.app->add_flag("--no-gt", args->no_gt, "do not look for the dataset's ground truth");
  c.app->add_option("--planes-gt", args->planes_gt,
                    "the simulator's planes_gt.json; default: beside the dataset's ground truth")
      ->check(CLI::ExistingFile);
  c.app->add_option("--align", args->options.align, "alignment before the error: se3, sim3, posyaw, origin, none")
      ->check(CLI::IsMember({"se3", "sim3", "posyaw", "origin", "none"}))
      ->capture_default_str();
  c.app->add_option("--max-path-points", args->options.max_path_points, "most poses drawn per path")
      ->check(CLI::Range(2, 100000000))
      ->capture_default_str();
  c.app->add_option("--max-series-points", args->options.max_series_points, "most samples per plotted series")
      ->check(CLI::Range(4, 100000000))
      ->capture_default_str();
  c.app->add_option("--out", args->out, "the HTML file to write")->required();
  c.run = [args] { return run_report(*args); };
  return c;
}

}  // namespace pgdvio::app
