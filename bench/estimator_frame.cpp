// Per-frame cost of the estimator (tracking + propagation + update + marginalization) at 640x480
// on rendered office frames, and micro-benchmarks of the filter core (IMU propagation over one
// 30 Hz frame interval, one EKF update of typical size). Issue target: <= 8 ms mean, p99 <= 20 ms
// per frame on one core.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <random>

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
    o.duration = 9.0;
    const sim::Simulation s(sim::load_scene(std::string(PGDVIO_SOURCE_DIR) + "/scenes/office.yaml"), o);
    sim::SimulatedSource src(s);
    r.calib = src.calibration();
    while (auto e = src.next()) r.events.push_back(std::move(*e));
    return r;
  }();
  return rec;
}

/// CPU time of this thread, ms: the per-frame figure that does not depend on other load.
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

void BM_EstimatorPerFrame(benchmark::State& st, const std::string& mode) {
  const Recording& rec = office();
  TimingStats all;
  double cpu_ms = 0.0;
  for (auto _ : st) {
    EstimatorOptions opt;
    opt.mode = mode;
    Estimator est(opt, rec.calib);
    const double c0 = thread_cpu_ms();
    for (const SensorEvent& e : rec.events) benchmark::DoNotOptimize(est.process(e));
    cpu_ms += thread_cpu_ms() - c0;
    all.merge(est.timings());
  }
  const long frames = all.frames();
  st.counters["frame_ms_mean"] = all.total.mean();
  // Quantiles to the histogram's 0.5 % resolution (timing_stats.hpp).
  st.counters["frame_ms_p50"] = all.total.quantile(0.5);
  st.counters["frame_ms_p99"] = all.total.quantile(0.99);
  st.counters["tracking_ms_p50"] = all.tracking.quantile(0.5);
  st.counters["update_ms_p50"] = all.update.quantile(0.5);
  st.counters["frames"] = static_cast<double>(frames) / st.iterations();
  // Wall-clock stage times above include waiting for a shared core; this does not.
  st.counters["cpu_ms_per_frame"] = frames ? cpu_ms / frames : 0.0;
}
BENCHMARK_CAPTURE(BM_EstimatorPerFrame, points, std::string("points"))->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_CAPTURE(BM_EstimatorPerFrame, mono, std::string("mono"))->Unit(benchmark::kMillisecond)->Iterations(2);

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
