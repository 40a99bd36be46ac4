// `pgdvio run`: streams a dataset through the Estimator and writes trajectory.tum (in the ground
// truth's frame) and summary.json. Progress with the real-time factor goes to stderr.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <string>
#include <unistd.h>
#include <vector>

#include "command.hpp"
#include "options_check.hpp"
#include "output_guard.hpp"
#include "pgdvio/core/error.hpp"
#include "pgdvio/core/options.hpp"
#include "pgdvio/estimator/estimator.hpp"
#include "pgdvio/estimator/frame_preparer.hpp"
#include "pgdvio/io/config.hpp"
#include "pgdvio/io/dataset.hpp"
#include "pgdvio/io/input_checks.hpp"
#include "pgdvio/io/plane_map_io.hpp"
#include "pgdvio/odometry.hpp"
#include "pgdvio/run_summary.hpp"
#include "pgdvio/report/frame_log.hpp"
#include "pgdvio/report/report.hpp"
#include "run_input.hpp"
#include "run_profile.hpp"

namespace pgdvio::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct RunArgs {
  std::string dataset;
  std::string config;
  std::string mode;
  std::string out;
  std::string output_frame = "auto";
  std::string output_clock = "camera";
  bool quiet = false;
  bool state_log = false;
  bool report = false;
  int threads = 2;       ///< 1: read and decode on the estimator's thread; more: a reader thread
  bool profile = false;  ///< print (and keep in summary.json) the time per stage
};

/// Log lines on stderr; a pending progress line is ended first so they do not interleave.
class StderrLogger final : public Logger {
 public:
  void log(LogLevel level, const std::string& message) override {
    if (level == LogLevel::kDebug) return;
    end_progress();
    const char* tag = level == LogLevel::kInfo ? "info" : level == LogLevel::kWarn ? "warn" : "error";
    std::fprintf(stderr, "[%s] %s\n", tag, message.c_str());
  }
  void progress(const std::string& line) {
    std::fprintf(stderr, "\r%s", line.c_str());
    std::fflush(stderr);
    open_ = true;
  }
  void end_progress() {
    if (open_) std::fprintf(stderr, "\n");
    open_ = false;
  }

 private:
  bool open_ = false;
};

/// trajectory.tum written pose by pose (the run holds no pose history): rows go to a temporary
/// file beside the target, renamed over it by finish(); unless finished, the file is removed.
/// Same format as write_tum_trajectory (stamps with 9 decimals, shortest round-trip values).
class TumStreamWriter {
 public:
  explicit TumStreamWriter(fs::path file) : file_(std::move(file)), tmp_(file_) {
    tmp_ += fmt::format(".tmp{}", static_cast<long>(::getpid()));
    f_ = std::fopen(tmp_.c_str(), "w");
    if (!f_) throw InputError(file_.string(), 0, "cannot create trajectory file");
    ok_ = std::fputs("# t tx ty tz qx qy qz qw\n", f_) >= 0;
  }
  TumStreamWriter(const TumStreamWriter&) = delete;
  TumStreamWriter& operator=(const TumStreamWriter&) = delete;
  ~TumStreamWriter() {
    if (f_) std::fclose(f_);
    std::error_code ec;
    if (!done_) fs::remove(tmp_, ec);
  }
  void write(Timestamp t, const Vec3& p, const Eigen::Quaterniond& q) {
    if (ok_)
      ok_ = std::fputs(fmt::format("{} {} {} {} {} {} {} {}\n", seconds_text(t), p.x(), p.y(), p.z(), q.x(),
                                   q.y(), q.z(), q.w())
                           .c_str(),
                       f_) >= 0;
    ++rows_;
  }
  void finish() {
    const bool closed = std::fclose(f_) == 0;
    f_ = nullptr;
    std::error_code ec;
    if (!ok_ || !closed) throw InputError(file_.string(), 0, "failed writing trajectory file");
    fs::rename(tmp_, file_, ec);
    if (ec) throw InputError(file_.string(), 0, "cannot rename the trajectory file: " + ec.message());
    done_ = true;
  }
  std::size_t rows() const { return rows_; }

 private:
  fs::path file_, tmp_;
  std::FILE* f_ = nullptr;
  bool ok_ = false, done_ = false;
  std::size_t rows_ = 0;
};

/// state.txt: after every processed frame, the IMU state, the calibration and the 1σ of the
/// pose, one row (header in the file). For checking bias and calibration convergence. No row for
/// the poses dead-reckoned while the filter re-initializes (there is no state then).
class StateLogWriter {
 public:
  explicit StateLogWriter(const fs::path& file) : f_(file) {
    if (!f_) throw InputError(file.string(), 0, "cannot create the state log");
    f_ << "# t_imu px py pz qx qy qz qw vx vy vz bgx bgy bgz bax bay baz"
          " q_ItoC_x q_ItoC_y q_ItoC_z q_ItoC_w p_IinC_x p_IinC_y p_IinC_z time_offset fx fy cx cy"
          " sigma_theta_x sigma_theta_y sigma_theta_z sigma_px sigma_py sigma_pz"
          " sigma_bgx sigma_bgy sigma_bgz sigma_bax sigma_bay sigma_baz slam_points\n";
  }
  void write(const State& st) {
    const ImuState& x = st.imu();
    const Eigen::Quaterniond q(x.R_ItoG()), qc(st.R_ItoC());
    std::string row = seconds_text(x.t);
    auto add = [&row](double v) { row += fmt::format(" {:.9g}", v); };
    for (double v : {x.p_IinG.x(), x.p_IinG.y(), x.p_IinG.z(), q.x(), q.y(), q.z(), q.w(), x.v_IinG.x(),
                     x.v_IinG.y(), x.v_IinG.z(), x.bg.x(), x.bg.y(), x.bg.z(), x.ba.x(), x.ba.y(), x.ba.z(),
                     qc.x(), qc.y(), qc.z(), qc.w(), st.p_IinC().x(), st.p_IinC().y(), st.p_IinC().z(),
                     st.time_offset(), st.camera().fx, st.camera().fy, st.camera().cx, st.camera().cy})
      add(v);
    auto sigmas = [&](const Variable& var, int first, int n) {
      for (int i = first; i < first + n; ++i)
        add(var.active() ? std::sqrt(std::max(0.0, st.covariance()(var.offset + i, var.offset + i))) : 0.0);
    };
    sigmas(st.imu_pose_var(), 0, 6);
    sigmas(st.imu_bg_var(), 0, 3);
    sigmas(st.imu_ba_var(), 0, 3);
    row += fmt::format(" {}\n", st.points().size());
    f_ << row;
  }
  void finish(const fs::path& file) {
    f_.close();
    if (!f_) throw InputError(file.string(), 0, "failed writing the state log");
  }

 private:
  std::ofstream f_;
};

std::string progress_line(long frames, long total, double data_s, double wall_s) {
  char buf[160];
  const double rtf = wall_s > 0 ? data_s / wall_s : 0.0;
  if (total > 0) {
    const int width = 30;
    const int filled = static_cast<int>(width * std::min(1.0, static_cast<double>(frames) / total));
    std::snprintf(buf, sizeof buf, "[%s%s] %ld/%ld frames  %.1f s data  %.2fx real time",
                  std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), frames,
                  total, data_s, rtf);
  } else {
    std::snprintf(buf, sizeof buf, "%ld frames  %.1f s data  %.2fx real time", frames, data_s, rtf);
  }
  return buf;
}

/// One line per drift detection applied since `*shown` (full mode, unless --quiet).
void print_new_detections(const Estimator& est, std::size_t* shown, StderrLogger& logger) {
  const DriftLog* log = est.drift_log();
  if (!log) return;
  for (; *shown < log->detections.size(); ++*shown) {
    const DriftRecord& d = log->detections[*shown];
    std::string pairs;
    for (const auto& [l, g] : d.pairs) pairs += fmt::format("{}{}->{}", pairs.empty() ? "" : " ", l, g);
    logger.log(LogLevel::kInfo, fmt::format("drift at t = {:.3f} s: planes {} merged; pose moved {:.3f} m, {:.2f} deg",
                                            ns_to_seconds(d.t), pairs, d.translation_m, d.rotation_deg));
  }
}

/// timings.txt's row for the frame just processed (the newest of the poses one event released).
FrameLogRecord frame_record(const Estimator& est, Timestamp t, long* observations_before) {
  const FrameTimings& tm = est.timings().last;
  const State* st = est.state();  // none while re-initializing after tracking was lost
  FrameLogRecord r{t, tm.total, tm.cpu_total, tm.tracking, tm.propagation, tm.update, tm.planes, tm.drift,
                tm.marginalization, est.stats().observations - *observations_before,
                st ? static_cast<long>(st->points().size()) : 0L, st ? static_cast<long>(st->planes().size()) : 0L};
  *observations_before = est.stats().observations;
  return r;
}

/// config.yaml: the configuration the run used, every estimator option resolved (`pgdvio config`).
void write_effective_config(const fs::path& file, Config config, EstimatorOptions opts) {
  config.estimator = YAML::Node();
  OptionYamlWriter estimator;
  estimator.section("estimator", opts);
  std::ofstream(file) << config_to_yaml(config) << estimator.text();
}

/// The input checks' warnings on stderr (summary.json counts them: run_summary).
void log_input_report(const InputReport& r, StderrLogger& logger) {
  for (const auto& [kind, n] : r.warnings) logger.log(LogLevel::kWarn, fmt::format("input: {} x {}", kind, n));
  if (r.warnings.count("imu_rate_mismatch"))
    logger.log(LogLevel::kWarn, fmt::format("input: the IMU runs at {:.1f} Hz but the calibration says {:.1f} Hz",
                                            r.imu_rate_measured, r.imu_rate_configured));
}

/// Checks the mode and the options the command line cannot leave to the library's asserts, naming
/// the config file's key and its line.
void validate(const RunArgs& args, const Config& config, EstimatorOptions& opts) {
  if (!args.mode.empty()) opts.mode = args.mode;
  check_estimator_options(opts, config);
  if (args.output_frame != "auto" && args.output_frame != "imu" && args.output_frame != "camera")
    throw InputError("--output-frame " + args.output_frame + ": expected imu or camera");
  if (args.output_clock != "imu" && args.output_clock != "camera")
    throw InputError("--output-clock " + args.output_clock + ": expected imu or camera");
}

int run(const RunArgs& args) {
  const Config config = args.config.empty() ? Config{} : load_config(args.config);
  EstimatorOptions opts;
  load_estimator_options(config, opts);
  validate(args, config, opts);
  const DatasetKind kind = detect_dataset(args.dataset, config.dataset.format);
  // The ground truth's frame: VCU-RVI bags give the IMU (body) pose, the folders the camera's.
  const bool imu_frame = args.output_frame == "auto" ? kind == DatasetKind::kBag : args.output_frame == "imu";
  const PoseClock clock = args.output_clock == "imu" ? PoseClock::kImu : PoseClock::kCamera;
  std::error_code ec;
  if (fs::exists(args.out, ec) && !fs::is_directory(args.out, ec))
    throw InputError(args.out, 0, "--out names a file, not a folder");
  // Every source's stream passes the input checks (dropped samples counted in the summary), on
  // the reader thread when there is one.
  auto checked = std::make_unique<CheckedSource>(open_dataset(args.dataset, config), args.dataset);
  const CheckedSource& checks = *checked;
  StderrLogger logger;
  Odometry odo(checked->calibration(), opts, 1000.0, &logger);  // the library's streaming interface
  const Estimator& est = odo.estimator();
  // With a reader thread, it also does the work on each frame's images that does not depend on
  // the filter's state (frame_preparer.hpp), ahead of the estimator: the same output.
  std::shared_ptr<FramePreparer> preparer;
  if (args.threads > 1) {
    preparer = std::make_shared<FramePreparer>(odo.calibration(), est.options());
    // The reader and the estimator keep one core each busy; OpenCV's own worker threads (KLT,
    // pyramids) would only compete with them: on 2 cores they cost 22 % more CPU per frame for
    // the same output (README, speed). So OpenCV gets the threads beyond the reader's.
    cv::setNumThreads(args.threads - 1);
  }
  RunInput input(std::move(checked), args.threads, {},
                 preparer ? FramePrepareFn([preparer](RgbdFrame& f) { return preparer->prepare(f); })
                          : FramePrepareFn());
  DatasetSource* source = &input.source();
  std::unique_ptr<RunProfiler> profiler;
  if (args.profile) profiler = std::make_unique<RunProfiler>();

  OutputGuard guard;
  const fs::path out(args.out);
  guard.track(out);
  fs::create_directories(out);
  std::size_t detections_shown = 0;
  TumStreamWriter traj(out / "trajectory.tum");
  FrameLogWriter frame_log(out / "timings.txt");
  long observations_logged = 0;
  std::unique_ptr<StateLogWriter> state_log;
  if (args.state_log) state_log = std::make_unique<StateLogWriter>(out / "state.txt");
  const long total = source->frame_count();
  // The bar redraws one line: only on a terminal (a log file would get every redraw).
  const bool show_progress = !args.quiet && isatty(fileno(stderr));
  const auto wall0 = Clock::now();
  auto last_print = wall0;
  Timestamp first_t = -1, last_t = 0;
  while (auto ev = source->next()) {
    if (const auto* f = std::get_if<RgbdFrame>(&*ev)) {
      if (first_t < 0) first_t = f->t;
      last_t = f->t;
    }
    if (profiler) profiler->begin_event();
    const std::vector<PoseEstimate> poses = odo.add(*ev);
    if (profiler) profiler->end_event(est, std::holds_alternative<RgbdFrame>(*ev));
    if (profiler) profiler->begin_output();
    Timestamp newest = 0;  // timings.txt's stamp: on the trajectory's clock
    for (const PoseEstimate& p : poses) {
      const PoseRow row = pose_row(p, imu_frame ? PoseFrame::kImu : PoseFrame::kCamera, clock);
      traj.write(row.t, row.p_BinW, row.q_BtoW);
      newest = row.t;
      if (state_log && est.state()) state_log->write(*est.state());
    }
    if (!poses.empty()) frame_log.write(frame_record(est, newest, &observations_logged));
    if (profiler) profiler->end_output();
    if (!args.quiet) print_new_detections(est, &detections_shown, logger);
    const auto now = Clock::now();
    if (show_progress && now - last_print > std::chrono::milliseconds(250)) {
      last_print = now;
      logger.progress(progress_line(est.stats().frames, total,
                                    first_t < 0 ? 0.0 : ns_to_seconds(last_t - first_t),
                                    std::chrono::duration<double>(now - wall0).count()));
    }
  }
  const double wall = std::chrono::duration<double>(Clock::now() - wall0).count();
  const double data = first_t < 0 ? 0.0 : ns_to_seconds(last_t - first_t);
  if (show_progress) logger.progress(progress_line(est.stats().frames, total, data, wall));
  logger.end_progress();
  // Not initialized at the end and no pose written: it never started. A run that ends while it
  // re-initializes after a loss has its dead-reckoned poses and is written whole.
  if (!est.initialized() && traj.rows() == 0)
    throw InputError(args.dataset, 0, "the filter never initialized: " + est.init_status());

  traj.finish();
  if (state_log) state_log->finish(out / "state.txt");
  frame_log.finish();
  write_effective_config(out / "config.yaml", config, opts);
  const InputReport input_report = checks.report();
  nlohmann::json summary =
      run_summary(odo, {args.dataset, dataset_kind_name(kind), imu_frame, static_cast<long>(traj.rows()), data,
                        wall, &input_report, clock == PoseClock::kImu});
  log_input_report(input_report, logger);
  if (profiler) {
    summary["profile"] = profiler->json(input, wall);
    std::fputs(profiler->table(summary["profile"]).c_str(), stderr);
  }
  std::ofstream(out / "summary.json") << summary.dump(2) << "\n";
  if (opts.use_planes()) {
    const std::vector<MapPlane> map = est.plane_map();
    write_plane_map_json(out / "planes.json", map);
    write_plane_map_ply(out / "planes.ply", map);
  }
  if (args.report) {  // with the dataset's ground truth when it has one (docs/report.md)
    const fs::path gt = find_ground_truth(out);
    const fs::path planes_gt = gt.empty() ? fs::path() : gt.parent_path() / "planes_gt.json";
    try {  // a bad ground-truth file must not cost the run's own output
      write_report({out, gt, fs::exists(planes_gt) ? planes_gt : fs::path()}, ReportOptions{}, out / "report.html");
    } catch (const InputError& e) {
      logger.log(LogLevel::kWarn, std::string("report.html not written: ") + e.what());
    }
  }
  guard.commit();
  std::fprintf(stderr, "wrote %s (%zu poses) and summary.json; %.1f s of data in %.1f s (%.2fx real time)\n",
               (out / "trajectory.tum").c_str(), traj.rows(), data, wall, wall > 0 ? data / wall : 0.0);
  return 0;
}

}  // namespace

Command make_run_command(CLI::App& parent) {
  auto args = std::make_shared<RunArgs>();
  Command c;
  c.app = parent.add_subcommand("run", "Run the estimator on a dataset");
  c.app->add_option("--dataset", args->dataset, "CID-SIMS folder, TUM RGB-D folder, simulator output or ROS1 .bag")
      ->required();
  c.app->add_option("--config", args->config, "YAML configuration (docs/config.md)");
  c.app->add_option("--mode", args->mode, "points | planes | full | mono (default: the config's, else points)");
  c.app->add_option("--out", args->out, "output folder")->required();
  c.app->add_option("--output-frame", args->output_frame,
                    "frame of trajectory.tum: imu or camera (default: the ground truth's)");
  c.app->add_option("--output-clock", args->output_clock,
                    "clock of trajectory.tum's stamps: camera (default; the frame's stamp) or imu (the "
                    "frame's stamp + the estimated time offset: the time the pose belongs to on the IMU "
                    "clock, for ground truth on that clock, e.g. an IMU made by simulate-imu)")
      ->capture_default_str();
  c.app->add_flag("--quiet", args->quiet, "no progress bar");
  c.app->add_option("--threads", args->threads,
                    "1: read and decode the dataset on the estimator's thread; 2 (default) or more: "
                    "decode ahead on a reader thread (same output)")
      ->check(CLI::Range(1, 64));
  c.app->add_flag("--profile", args->profile,
                  "print the wall and CPU time per stage (reader, decoder, estimator stages, output) and "
                  "the share of time the estimator waited for input; also in summary.json's profile");
  c.app->add_flag("--state-log", args->state_log,
                  "also write state.txt: per frame the IMU state (velocity, biases), the calibration and "
                  "the pose's 1-sigma");
  c.app->add_flag("--report", args->report,
                  "also write report.html (pgdvio report, with the dataset's ground truth when it has one)");
  c.run = [args] { return run(*args); };
  return c;
}

}  // namespace pgdvio::app
