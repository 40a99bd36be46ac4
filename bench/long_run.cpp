// Long run: the estimator (points mode) on a long simulated sequence rendered in process, with
// peak memory and per-frame time reported for every simulated minute. It shows that memory does
// not grow with the sequence after the start (target: peak RSS grows < 20 MB after the first
// minute) and that the per-frame cost does not grow (the sliding window and the SLAM point set
// are bounded, timings are fixed-size histograms, nothing is kept per frame).
//
//   bench_long_run [--minutes M] [--width W --height H] [--scene FILE] [--csv FILE]
//
// Times are the thread's CPU time (the machine is shared; wall time would measure the load).
// Each minute's row also gives the CPU time of the whole process (every thread) and the wall
// time it took: their ratio is the share of a core the run got, which on a loaded machine sets
// how long the run lasts.
// Defaults: 30 minutes of the corridor-loop scene driven in loops, 320x240. The simulator's IMU
// stream is synthesized for the whole sequence up front (Simulation), before the first frame, so
// it counts in the first minute's peak and not in the growth after it.
#include <sys/resource.h>
#include <time.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "pgdvio/estimator/estimator.hpp"
#include "pgdvio/points/stage_clock.hpp"
#include "pgdvio/sim/simulation.hpp"
#include "pgdvio/sim/source.hpp"

namespace {

/// CPU time of the whole process (every thread, user + system), s: what the run costs the machine.
double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

/// Wall-clock time, s.
double wall_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// A field of /proc/self/status in kB (VmRSS: now, VmHWM: peak), 0 if unavailable.
long proc_status_kb(const char* field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::size_t n = std::strlen(field);
  while (std::getline(in, line))
    if (line.compare(0, n, field) == 0) return std::atol(line.c_str() + n + 1);
  return 0;
}

struct Args {
  double minutes = 30.0;
  int width = 320, height = 240;
  std::string scene = std::string(PGDVIO_SOURCE_DIR) + "/scenes/corridor-loop.yaml";
  std::string csv;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--minutes") a.minutes = std::atof(v.c_str());
    else if (k == "--width") a.width = std::atoi(v.c_str());
    else if (k == "--height") a.height = std::atoi(v.c_str());
    else if (k == "--scene") a.scene = v;
    else if (k == "--csv") a.csv = v;
    else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      std::exit(2);
    }
  }
  return a;
}

/// Per-minute record.
struct Minute {
  int index = 0;
  long frames = 0;
  double est_ms = 0.0, est_max_ms = 0.0, render_ms = 0.0;  ///< per pose, max per call, per pose
  long rss_kb = 0, hwm_kb = 0;
  double cpu_s = 0.0, wall_s = 0.0;  ///< process CPU time and wall time of the minute, s
};

}  // namespace

int main(int argc, char** argv) {
  using namespace pgdvio;
  const Args args = parse(argc, argv);
  sim::Scene scene = sim::load_scene(args.scene);
  sim::SimulationOverrides o;
  o.width = args.width;
  o.height = args.height;
  o.duration = args.minutes * 60.0;
  // Enough loops of the scene's route to keep moving for the whole duration.
  {
    const sim::Simulation one(scene, sim::SimulationOverrides{-1, -1.0, 16, 16});
    const double loop_s = ns_to_seconds(one.trajectory().t_end() - one.trajectory().t0());
    scene.trajectory.loops = std::max(1, static_cast<int>(std::ceil(o.duration / loop_s)) + 1);
  }
  const sim::Simulation simulation(scene, o);
  sim::SimulatedSource source(simulation);
  Estimator est(EstimatorOptions{}, source.calibration());
  std::printf("%s, %d loops, %.0f s, %zu frames at %dx%d; peak RSS after setup %.1f MB\n", scene.name.c_str(),
              scene.trajectory.loops, o.duration, simulation.frame_count(), args.width, args.height,
              proc_status_kb("VmHWM:") / 1024.0);
  std::printf("%6s %7s %12s %12s %12s %9s %9s %9s %9s\n", "minute", "frames", "est cpu ms", "max ms", "render ms",
              "RSS MB", "peak MB", "cpu s", "wall s");
  std::vector<Minute> minutes;
  Minute cur;
  const Timestamp t0 = simulation.t_begin();
  long poses = 0;
  const double cpu_start = process_cpu_s(), wall_start = wall_s();
  double cpu_mark = cpu_start, wall_mark = wall_start;
  while (true) {
    const double r0 = thread_cpu_ms();
    auto e = source.next();
    if (!e) break;
    const double render = thread_cpu_ms() - r0;
    const bool frame = std::holds_alternative<RgbdFrame>(*e);
    const Timestamp t = frame ? std::get<RgbdFrame>(*e).t : std::get<ImuSample>(*e).t;
    const int m = static_cast<int>(ns_to_seconds(t - t0) / 60.0);
    if (m != cur.index && cur.frames > 0) {
      cur.est_ms /= static_cast<double>(cur.frames);
      cur.render_ms /= static_cast<double>(cur.frames);
      cur.rss_kb = proc_status_kb("VmRSS:");
      cur.hwm_kb = proc_status_kb("VmHWM:");
      cur.cpu_s = process_cpu_s() - cpu_mark;
      cur.wall_s = wall_s() - wall_mark;
      cpu_mark += cur.cpu_s;
      wall_mark += cur.wall_s;
      std::printf("%6d %7ld %12.2f %12.2f %12.2f %9.1f %9.1f %9.1f %9.1f\n", cur.index + 1, cur.frames, cur.est_ms,
                  cur.est_max_ms, cur.render_ms, cur.rss_kb / 1024.0, cur.hwm_kb / 1024.0, cur.cpu_s, cur.wall_s);
      std::fflush(stdout);
      minutes.push_back(cur);
      cur = Minute{};
      cur.index = m;
    }
    // A frame is processed when the IMU covers it, inside a later process() call: every call's
    // time counts, per pose that came out.
    const double e0 = thread_cpu_ms();
    const long out = static_cast<long>(est.process(*e).size());
    const double ms = thread_cpu_ms() - e0;
    poses += out;
    cur.frames += out;
    cur.est_ms += ms;
    cur.est_max_ms = std::max(cur.est_max_ms, ms);
    if (frame) cur.render_ms += render;
  }
  if (minutes.size() < 2) {
    std::printf("too short for a comparison (%zu minutes)\n", minutes.size());
    return 1;
  }
  const Minute& first = minutes.front();
  const Minute& last = minutes.back();
  double early = 0.0, late = 0.0;  // mean per-frame time of the first and last five minutes
  const std::size_t k = std::min<std::size_t>(5, minutes.size() / 2);
  for (std::size_t i = 0; i < k; ++i) {
    early += minutes[i].est_ms / static_cast<double>(k);
    late += minutes[minutes.size() - 1 - i].est_ms / static_cast<double>(k);
  }
  std::printf("poses %ld of %ld frames; warnings:", poses, est.stats().frames);
  for (const auto& [kind, n] : est.stats().warnings) std::printf(" %s %ld", kind.c_str(), n);
  const HealthMonitor& hm = est.health_monitor();
  const double frames = static_cast<double>(std::max(1L, est.stats().frames_processed));
  std::printf("\nhealth: %ld covariance checks, %.3f ms CPU each, %.4f ms per frame (of %.2f ms per frame in all); "
              "%zu degradation records, %zu lost intervals, %ld re-initializations\n",
              hm.covariance_checks(), hm.covariance_check_ms() / std::max(1L, hm.covariance_checks()),
              hm.covariance_check_ms() / frames, est.timings().cpu_total.mean(), hm.records().size(),
              est.health().lost_intervals.size(), est.health().reinitializations);
  std::printf("peak RSS growth after minute 1: %.1f MB (%.1f -> %.1f MB)\n",
              (last.hwm_kb - first.hwm_kb) / 1024.0, first.hwm_kb / 1024.0, last.hwm_kb / 1024.0);
  std::printf("whole run: %.0f s process CPU (all threads), %.0f s wall\n", process_cpu_s() - cpu_start,
              wall_s() - wall_start);
  std::printf("per-frame time, first %zu min %.2f ms, last %zu min %.2f ms (ratio %.2f)\n", k, early, k, late,
              late / early);
  if (!args.csv.empty()) {
    std::ofstream csv(args.csv);
    csv << "minute,frames,est_ms,est_max_ms,render_ms,rss_mb,peak_mb,cpu_s,wall_s\n";
    for (const Minute& mi : minutes)
      csv << mi.index + 1 << ',' << mi.frames << ',' << mi.est_ms << ',' << mi.est_max_ms << ',' << mi.render_ms
          << ',' << mi.rss_kb / 1024.0 << ',' << mi.hwm_kb / 1024.0 << ',' << mi.cpu_s << ',' << mi.wall_s << '\n';
  }
  return 0;
}
