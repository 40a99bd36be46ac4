// AHC plane extraction (src/planes) on the real TUM fr3/cabinet key frames, 640x480, one core,
// back-projection included (the per-camera ray table is built once, outside the loop).
// Bar: CAPE (../shared/anchors/cape) on the same frames; bench/cape_ratio.py runs both back to
// back and prints the ratio. Each iteration extracts the next key frame; `median_ms` is the
// median wall time over all iterations, `cpu_median_ms` the median over the frames of each
// frame's lowest thread-CPU time (CAPE's harness: best of its repetitions per frame).
// Measured 2026-12-12 (5 repetitions, machine shared, load average ~5.5), median_ms:
//   10 px + refinement 4.32, 20 px + refinement 2.66, 10 px without 3.09, 20 px without 1.42.
#include <benchmark/benchmark.h>

#include <opencv2/imgcodecs.hpp>
#include <ctime>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "pgdvio/planes/plane_extractor.hpp"

namespace {

const std::vector<cv::Mat>& key_frames() {
  static const std::vector<cv::Mat> frames = [] {
    std::vector<cv::Mat> out;
    const std::filesystem::path dir = std::filesystem::path(PGDVIO_SHARED_DATA) / "tum_fr3_cabinet_keyframes" / "depth";
    for (int i = 0;; ++i) {
      char name[64];
      std::snprintf(name, sizeof name, "%04d_depth_raw.png", i);
      const cv::Mat raw = cv::imread((dir / name).string(), cv::IMREAD_UNCHANGED);
      if (raw.empty()) break;
      cv::Mat z;
      raw.convertTo(z, CV_32FC1, 1.0 / 5000.0);  // metres × 5000
      out.push_back(z);
    }
    return out;
  }();
  return frames;
}

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

/// PGDVIO_BENCH_PLANES_JSON=FILE: each key frame's planes (n, d with n·x = d, m; points), for
/// comparing what is found with another extractor's output (bench/cape_ratio.py). The file of
/// the last configuration run is kept: filter to one configuration.
void write_planes_json(const std::map<std::size_t, std::vector<pgdvio::PlaneObservation>>& per_frame) {
  const char* file = std::getenv("PGDVIO_BENCH_PLANES_JSON");
  if (!file) return;
  std::ofstream f(file);
  f.precision(17);  // every bit, so that two builds' planes compare exactly
  f << "{\"frames\": [\n";
  for (auto it = per_frame.begin(); it != per_frame.end(); ++it) {
    f << "  {\"frame\": " << it->first << ", \"planes\": [";
    for (std::size_t i = 0; i < it->second.size(); ++i) {
      const pgdvio::PlaneObservation& p = it->second[i];
      f << (i ? ", " : "") << "{\"n\": [" << p.n.x() << ", " << p.n.y() << ", " << p.n.z() << "], \"d\": " << p.d
        << ", \"points\": " << p.num_points << "}";
    }
    f << "]}" << (std::next(it) == per_frame.end() ? "" : ",") << "\n";
  }
  f << "]}\n";
}

void extract(benchmark::State& state) {
  const std::vector<cv::Mat>& frames = key_frames();
  if (frames.empty()) {
    state.SkipWithError("no fr3/cabinet key frames in PGDVIO_SHARED_DATA");
    return;
  }
  pgdvio::CameraModel cam;
  cam.fx = 535.4, cam.fy = 539.2, cam.cx = 320.1, cam.cy = 247.6;
  pgdvio::PlaneExtractorOptions opt;
  opt.block_size = static_cast<int>(state.range(0));
  opt.refine = state.range(1) != 0;
  pgdvio::PlaneExtractor ex(cam, opt);
  std::vector<double> ms, blocks, ahc, refine, fit;
  std::map<std::size_t, double> best_cpu;  // per key frame: the lowest thread CPU over the passes
  std::map<std::size_t, std::vector<pgdvio::PlaneObservation>> found;
  std::size_t k = 0, planes = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = thread_cpu_ms();
    pgdvio::PlaneExtractorStats st;
    const std::vector<pgdvio::PlaneObservation> p = ex.extract(frames[k % frames.size()], &st);
    const double cpu = thread_cpu_ms() - c0;
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    const std::size_t frame = k % frames.size();
    if (!best_cpu.count(frame) || cpu < best_cpu[frame]) best_cpu[frame] = cpu;
    if (!found.count(frame)) found[frame] = p;
    blocks.push_back(st.ms_blocks);
    ahc.push_back(st.ms_ahc);
    refine.push_back(st.ms_refine);
    fit.push_back(st.ms_fit);
    planes += p.size();
    benchmark::DoNotOptimize(p.data());
    ++k;
  }
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  state.counters["median_ms"] = median(ms);
  // As the CAPE harness reports it: per frame the best thread CPU of the passes over the frames,
  // then the median over the frames (all frames only once min_time covers a whole pass).
  std::vector<double> cpu;
  for (const auto& [f, c] : best_cpu) cpu.push_back(c);
  state.counters["cpu_median_ms"] = median(cpu);
  state.counters["frames_timed"] = static_cast<double>(cpu.size());
  write_planes_json(found);
  // The extractor's own steps (PlaneExtractorStats), medians: where the time goes.
  state.counters["blocks_ms"] = median(blocks);
  state.counters["ahc_ms"] = median(ahc);
  state.counters["refine_ms"] = median(refine);
  state.counters["fit_ms"] = median(fit);
  state.counters["planes"] = static_cast<double>(planes) / static_cast<double>(k);
}

}  // namespace

// Args: block size (px), pixel refinement of border blocks (0/1).
BENCHMARK(extract)->ArgNames({"block", "refine"})->Args({10, 1})->Args({20, 1})->Args({10, 0})->Args({20, 0})
    ->Unit(benchmark::kMillisecond)->MinTime(1.0);
