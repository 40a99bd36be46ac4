#include "run_profile.hpp"

#include <fmt/format.h>
#include <sys/resource.h>

namespace pgdvio::app {
namespace {

/// Estimator stages of one frame: (name, wall ms, thread CPU ms). Drift has no CPU figure.
std::vector<std::tuple<const char*, double, double>> frame_stages(const FrameTimings& t) {
  return {{"estimator: tracking", t.tracking, t.cpu_pyramid + t.cpu_klt + t.cpu_ransac + t.cpu_detection + t.cpu_depth},
          {"estimator: propagation", t.propagation, t.cpu_propagation},
          {"estimator: point update", t.update, t.cpu_msckf + t.cpu_slam + t.cpu_promotion},
          {"estimator: planes", t.planes, t.cpu_plane_extraction + t.cpu_plane_update},
          {"  plane extraction (CPU)", 0.0, t.cpu_plane_extraction},
          {"  plane update (CPU)", 0.0, t.cpu_plane_update},
          {"estimator: drift", t.drift, -1.0},
          {"estimator: marginalization", t.marginalization, t.cpu_marginalization},
          {"estimator: frame total", t.total, t.cpu_total}};
}

nlohmann::json stage_json(const std::string& name, const std::string& thread, const StageTime& t, long frames) {
  const double n = frames > 0 ? static_cast<double>(frames) : 1.0;
  return {{"stage", name}, {"thread", thread}, {"wall_ms_per_frame", t.wall_ms / n},
          {"cpu_ms_per_frame", t.cpu_ms < 0 ? nlohmann::json(nullptr) : nlohmann::json(t.cpu_ms / n)},
          {"wall_s", t.wall_ms * 1e-3}, {"calls", t.count}};
}

double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

}  // namespace

void RunProfiler::begin_event() {
  w0_ = source_wall_ms();
  c0_ = source_thread_cpu_ms();
}

void RunProfiler::end_event(const Estimator& est, bool frame) {
  (frame ? frames_ : imu_).add(source_wall_ms() - w0_, source_thread_cpu_ms() - c0_);
  if (est.timings().frames() == frames_seen_) return;
  frames_seen_ = est.timings().frames();
  const auto st = frame_stages(est.timings().last);
  if (stages_.empty())
    for (const auto& [name, w, c] : st) stages_.push_back({name, {}});
  for (std::size_t i = 0; i < st.size(); ++i) {
    StageTime& t = stages_[i].t;
    t.add(std::get<1>(st[i]), std::get<2>(st[i]));
    if (std::get<2>(st[i]) < 0) t.cpu_ms = -1.0;  // not measured
  }
}

void RunProfiler::begin_output() {
  ow0_ = source_wall_ms();
  oc0_ = source_thread_cpu_ms();
}

void RunProfiler::end_output() { output_.add(source_wall_ms() - ow0_, source_thread_cpu_ms() - oc0_); }

nlohmann::json RunProfiler::json(const RunInput& input, double loop_wall_s) const {
  const SourceProfile in = input.profile();
  const long frames = in.frames.count;
  const std::string reader = input.reader_thread() ? "reader" : "estimator";
  nlohmann::json rows = nlohmann::json::array();
  rows.push_back(stage_json("input: IMU text", reader, in.imu, frames));
  if (const DecodeTimes* d = input.decode_times()) {
    rows.push_back(stage_json("input: image file read", reader, d->read, frames));
    rows.push_back(stage_json("input: image decode", reader, d->decode, frames));
  }
  rows.push_back(stage_json("input: frames total", reader, in.frames, frames));
  if (in.prepare.count > 0) rows.push_back(stage_json("input: frame preparation", reader, in.prepare, frames));
  // A frame is processed when the IMU covers its time, often on an IMU event: one row for both.
  StageTime process = imu_;
  process.wall_ms += frames_.wall_ms;
  process.cpu_ms += frames_.cpu_ms;
  process.count += frames_.count;
  rows.push_back(stage_json("estimator: process() calls", "estimator", process, frames));
  for (const Stage& s : stages_) rows.push_back(stage_json(s.name, "estimator", s.t, frames));
  rows.push_back(stage_json("output: trajectory writing", "estimator", output_, frames));
  rows.push_back(stage_json("waited for input", "estimator", in.wait, frames));
  const double wait_s = in.wait.wall_ms * 1e-3;
  return {{"frames", frames},
          {"threads", input.reader_thread() ? "estimator + reader" : "one"},
          {"stages", rows},
          {"estimator_thread_wall_s", loop_wall_s},
          {"estimator_wait_share", loop_wall_s > 0 ? wait_s / loop_wall_s : 0.0},
          {"process_cpu_s", process_cpu_s()},
          {"queue_max_frames", in.queue_max_frames},
          {"frames_unprepared", in.frames_unprepared},
          {"queue_max_mb", in.queue_max_mb}};
}

std::string RunProfiler::table(const nlohmann::json& p) const {
  std::string s = fmt::format("profile ({} frames; threads: {}), per frame:\n", p["frames"].get<long>(),
                              p["threads"].get<std::string>());
  s += fmt::format("  {:<30} {:>10} {:>10} {:>10}  {}\n", "stage", "wall ms", "CPU ms", "wall s", "thread");
  for (const auto& r : p["stages"]) {
    const std::string cpu = r["cpu_ms_per_frame"].is_null() ? "-" : fmt::format("{:.3f}", r["cpu_ms_per_frame"].get<double>());
    s += fmt::format("  {:<30} {:>10.3f} {:>10} {:>10.2f}  {}\n", r["stage"].get<std::string>(),
                     r["wall_ms_per_frame"].get<double>(), cpu, r["wall_s"].get<double>(), r["thread"].get<std::string>());
  }
  s += fmt::format("  estimator thread {:.2f} s, of which waiting for input {:.1f} %; process CPU {:.2f} s",
                   p["estimator_thread_wall_s"].get<double>(), 100.0 * p["estimator_wait_share"].get<double>(),
                   p["process_cpu_s"].get<double>());
  if (p["queue_max_frames"].get<long>() > 0)
    s += fmt::format("; queue peak {} frames, {:.1f} MB", p["queue_max_frames"].get<long>(), p["queue_max_mb"].get<double>());
  if (p["frames_unprepared"].get<long>() > 0)
    s += fmt::format("; {} frames handed over unprepared (their preparation is in the estimator's stages)",
                     p["frames_unprepared"].get<long>());
  return s + "\n";
}

}  // namespace pgdvio::app
