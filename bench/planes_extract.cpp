// AHC plane extraction (src/planes) on the real TUM fr3/cabinet key frames, 640x480, one core,
// back-projection included (the per-camera ray table is built once, outside the loop).
// Bar (DESIGN.md): CAPE takes 1.6 ms median with 20 px cells and 2.7 ms with 10 px cells here.
// Each iteration extracts the next key frame; `median_ms` is the median over all frames.
// Measured 2026-12-12 (5 repetitions, machine shared, load average ~5.5), median_ms:
//   10 px + refinement 4.32, 20 px + refinement 2.66, 10 px without 3.09, 20 px without 1.42.
#include <benchmark/benchmark.h>

#include <opencv2/imgcodecs.hpp>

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
  std::vector<double> ms;
  std::size_t k = 0, planes = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<pgdvio::PlaneObservation> p = ex.extract(frames[k % frames.size()]);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    planes += p.size();
    benchmark::DoNotOptimize(p.data());
    ++k;
  }
  std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
  state.counters["median_ms"] = ms[ms.size() / 2];
  state.counters["planes"] = static_cast<double>(planes) / static_cast<double>(k);
}

}  // namespace

// Args: block size (px), pixel refinement of border blocks (0/1).
BENCHMARK(extract)->ArgNames({"block", "refine"})->Args({10, 1})->Args({20, 1})->Args({10, 0})->Args({20, 0})
    ->Unit(benchmark::kMillisecond)->MinTime(1.0);
