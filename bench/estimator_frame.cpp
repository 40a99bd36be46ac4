// Per-frame cost of the estimator (tracking + propagation + update + marginalization) at 640x480
// on rendered office frames, and micro-benchmarks of the filter core (IMU propagation over one
// 30 Hz frame interval, one EKF update of typical size). Issue target: <= 8 ms mean, p99 <= 20 ms
// per frame on one core. With PGDVIO_BENCH_FRAMES=DIR the per-frame stage CPU times (of each
// frame's best iteration) go to DIR/frames_<mode>.csv (to find the slow frames and what makes them slow).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <opencv2/core/utility.hpp>
#include <random>

#include "pgdvio/core/assert.hpp"
#include "pgdvio/estimator/estimator.hpp"
#include "pgdvio/imu/propagator.hpp"
#include "pgdvio/sim/simulation.hpp"
#include "pgdvio/sim/source.hpp"
#include "pgdvio/state/state.hpp"

namespace pgdvio {
namespace {

struct Recording {
  std::vector<SensorEvent> events;
  SensorCalibration calib;
};

/// The office scene's still start and its first metres of driving, rendered once.
const Recording& office() {
  static const Recording rec = [] {
    Recording r;
    sim::SimulationOverrides o;
    // 9 s by default; PGDVIO_BENCH_DURATION (s) for a longer look at rare slow frames.
    const char* d = std::getenv("PGDVIO_BENCH_DURATION");
    o.duration = d ? std::atof(d) : 9.0;
    const sim::Simulation s(sim::load_scene(std::string(PGDVIO_SOURCE_DIR) + "/scenes/office.yaml"), o);
    sim::SimulatedSource src(s);
    r.calib = src.calibration();
    while (auto e = src.next()) r.events.push_back(std::move(*e));
    return r;
  }();
  return rec;
}

/// Exact quantile of rank round(p (n - 1)) (the same definition as TimingHistogram).
double quantile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::ptrdiff_t>(p * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[static_cast<size_t>(k)];
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

/// Every processed frame's timings (of its best iteration), in order, as CSV if PGDVIO_BENCH_FRAMES
/// names a folder.
void write_frames(const std::vector<FrameTimings>& frames, const std::string& mode) {
  const char* dir = std::getenv("PGDVIO_BENCH_FRAMES");
  if (!dir) return;
  std::ofstream f(std::string(dir) + "/frames_" + mode + ".csv");
  f << "frame,wall_total,cpu_total,pyramid,klt,ransac,detection,depth,propagation,msckf,slam,"
       "promotion,marginalization,plane_extraction,plane_update\n";
  for (size_t i = 0; i < frames.size(); ++i) {
    const FrameTimings& t = frames[i];
    f << i << ',' << t.total << ',' << t.cpu_total << ',' << t.cpu_pyramid << ',' << t.cpu_klt
      << ',' << t.cpu_ransac << ',' << t.cpu_detection << ',' << t.cpu_depth << ','
      << t.cpu_propagation << ',' << t.cpu_msckf << ',' << t.cpu_slam << ',' << t.cpu_promotion
      << ',' << t.cpu_marginalization << ',' << t.cpu_plane_extraction << ',' << t.cpu_plane_update
      << '\n';
  }
}

// One core: OpenCV's parallel loops (KLT, pyramids) run on the calling thread, so the thread CPU
// time is the whole cost of a frame. Wall time also counts waiting for a core on a busy machine;
// CPU time does not, but on this shared machine it still picks up rare inflated frames (a frame
// of 0.2 ms work measured at 60 ms). The input and the estimator are deterministic, so every
// iteration does the same work per frame: the per-frame minimum over the iterations ("best") is
// the cost without such interference.
void BM_EstimatorPerFrame(benchmark::State& st, const std::string& mode, bool one_core, int plane_block = 0) {
  const Recording& rec = office();
  const int cv_threads = cv::getNumThreads();
  if (one_core) cv::setNumThreads(1);
  std::vector<double> wall, cpu, best;
  std::vector<FrameTimings> frames, best_frames;
  for (auto _ : st) {
    EstimatorOptions opt;
    opt.mode = mode;
    if (plane_block > 0) opt.plane_extractor.block_size = plane_block;
    Estimator est(opt, rec.calib);
    frames.clear();
    for (const SensorEvent& e : rec.events) {
      const long before = est.stats().frames_processed;
      benchmark::DoNotOptimize(est.process(e));
      if (est.stats().frames_processed > before) frames.push_back(est.timings().last);
    }
    if (best_frames.empty()) best_frames = frames;
    PGDVIO_ASSERT(best_frames.size() == frames.size());
    for (size_t i = 0; i < frames.size(); ++i) {
      wall.push_back(frames[i].total);
      cpu.push_back(frames[i].cpu_total);
      if (frames[i].cpu_total < best_frames[i].cpu_total) best_frames[i] = frames[i];
    }
  }
  cv::setNumThreads(cv_threads);
  for (const FrameTimings& t : best_frames) best.push_back(t.cpu_total);
  write_frames(best_frames, (one_core ? mode : mode + "_opencv_threads") +
                                (plane_block > 0 ? "_block" + std::to_string(plane_block) : ""));
  st.counters["frame_ms_mean"] = mean(wall);
  st.counters["frame_ms_p50"] = quantile(wall, 0.5);
  st.counters["frame_ms_p99"] = quantile(wall, 0.99);
  st.counters["cpu_ms_mean"] = mean(cpu);
  st.counters["cpu_ms_p99"] = quantile(cpu, 0.99);
  st.counters["best_cpu_ms_mean"] = mean(best);
  st.counters["best_cpu_ms_p99"] = quantile(best, 0.99);
  st.counters["best_cpu_ms_max"] = best.empty() ? 0.0 : *std::max_element(best.begin(), best.end());
  st.counters["frames"] = static_cast<double>(best.size());
}
BENCHMARK_CAPTURE(BM_EstimatorPerFrame, points, std::string("points"), true)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_EstimatorPerFrame, mono, std::string("mono"), true)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_EstimatorPerFrame, planes, std::string("planes"), true)->Unit(benchmark::kMillisecond)->Iterations(3);
// Full mode (planes + the drift stage, Sec. III-F: a detection attempt every 5 frames and the
// duplicate fusion). The office start has no revisit: most attempts end before the matcher.
BENCHMARK_CAPTURE(BM_EstimatorPerFrame, full, std::string("full"), true)->Unit(benchmark::kMillisecond)->Iterations(3);
// Planes mode with 20 px extraction blocks (the default is 10 px): what the plane stage costs then.
BENCHMARK_CAPTURE(BM_EstimatorPerFrame, planes_block20, std::string("planes"), true, 20)->Unit(benchmark::kMillisecond)->Iterations(3);
// As `pgdvio run` does by default: OpenCV's own worker threads (their CPU time is not in the
// thread-CPU counters), so only the wall times compare; on a loaded machine its parallel KLT waits
// for a second core.
BENCHMARK_CAPTURE(BM_EstimatorPerFrame, points_opencv_threads, std::string("points"), false)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_EstimatorPerFrame, mono_opencv_threads, std::string("mono"), false)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_PropagateOneFrameInterval(benchmark::State& st) {
  Propagator p(ImuNoise{}, 9.81);
  for (int i = 0; i <= 20; ++i)
    p.feed(ImuSample{seconds_to_ns(0.005 * i), Vec3(0.1, -0.2, 0.3), Vec3(0.2, 0.1, 9.8)});
  ImuState x;
  for (auto _ : st) benchmark::DoNotOptimize(p.propagate(x, seconds_to_ns(1.0 / 30)));
}
BENCHMARK(BM_PropagateOneFrameInterval)->Unit(benchmark::kMicrosecond);

/// One compressed MSCKF-style update: `rows` residuals over the 11 clones and the calibration.
void BM_EkfUpdate(benchmark::State& st) {
  const int rows = static_cast<int>(st.range(0));
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0.0, 1.0);
  StateOptions opt;
  SensorCalibration calib;
  calib.camera.fx = calib.camera.fy = 500;
  State s0(opt, calib);
  Mat15 P = Mat15::Identity() * 1e-4;
  s0.set_imu_covariance(P);
  for (int k = 0; k < 11; ++k) {
    s0.propagate(s0.imu(), Mat15::Identity(), Mat15::Identity() * 1e-6);
    s0.clone(k + 1);
  }
  std::vector<const Variable*> vars;
  for (const auto& [t, c] : s0.clones()) vars.push_back(&c.var);
  MatX H(rows, 66);
  VecX r(rows);
  for (int i = 0; i < rows; ++i) {
    r(i) = 1e-3 * n(rng);
    for (int j = 0; j < 66; ++j) H(i, j) = n(rng);
  }
  for (auto _ : st) {
    State s = s0;
    std::vector<const Variable*> v;
    for (const auto& [t, c] : s.clones()) v.push_back(&c.var);
    s.update(v, H, r, 1.0);
    benchmark::DoNotOptimize(s.covariance().data());
  }
}
BENCHMARK(BM_EkfUpdate)->Arg(66)->Arg(200)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace pgdvio
