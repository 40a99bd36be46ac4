// Per-frame cost of the point front end (KLT + FAST + RANSAC + depth look-up) on the real
// TUM fr1/desk frames, 640x480, one thread.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "pgdvio/points/point_tracker.hpp"

namespace {

namespace fs = std::filesystem;

std::vector<pgdvio::RgbdFrame> load_frames() {
  const fs::path dir = fs::path(PGDVIO_SHARED_DATA) / "tum_fr1_desk_9frames";
  std::vector<pgdvio::RgbdFrame> frames;
  if (!fs::exists(dir)) return frames;
  std::map<double, fs::path> rgb, depth;
  for (const auto& e : fs::directory_iterator(dir / "rgb")) rgb[std::stod(e.path().stem())] = e.path();
  for (const auto& e : fs::directory_iterator(dir / "depth")) depth[std::stod(e.path().stem())] = e.path();
  for (const auto& [t, path] : rgb) {
    auto best = depth.begin();
    for (auto it = depth.begin(); it != depth.end(); ++it)
      if (std::abs(it->first - t) < std::abs(best->first - t)) best = it;
    pgdvio::RgbdFrame f;
    f.t = static_cast<pgdvio::Timestamp>(t * 1e9);
    f.color = cv::imread(path.string(), cv::IMREAD_COLOR);
    cv::imread(best->second.string(), cv::IMREAD_ANYDEPTH).convertTo(f.depth, CV_32FC1, 1.0 / 5000);
    frames.push_back(f);
  }
  return frames;
}

void BM_PointTrackerFr1Desk(benchmark::State& state) {
  cv::setNumThreads(1);
  const auto frames = load_frames();
  if (frames.empty()) {
    state.SkipWithError("fixture tum_fr1_desk_9frames absent");
    return;
  }
  pgdvio::CameraModel cam;
  cam.fx = 517.3;
  cam.fy = 516.5;
  cam.cx = 318.6;
  cam.cy = 255.3;
  pgdvio::PointTracker tracker(cam);
  // Play the 9 frames forwards then backwards so that the motion stays continuous.
  size_t k = 0;
  int dir = 1;
  pgdvio::Timestamp t = 0;
  for (auto _ : state) {
    pgdvio::RgbdFrame f = frames[k];
    f.t = ++t;
    benchmark::DoNotOptimize(tracker.track(f));
    if (k + dir >= frames.size()) dir = -dir;
    k += dir;
  }
  state.SetLabel("640x480, 200 features");
}
BENCHMARK(BM_PointTrackerFr1Desk)->Unit(benchmark::kMillisecond)->Repetitions(3)->ReportAggregatesOnly(true);

}  // namespace

namespace {

// Breakdown of the front end's fixed per-frame costs on the same frames.
void BM_PyramidWithDerivatives(benchmark::State& state) {
  cv::setNumThreads(1);
  const auto frames = load_frames();
  if (frames.empty()) {
    state.SkipWithError("fixture tum_fr1_desk_9frames absent");
    return;
  }
  cv::Mat gray;
  cv::cvtColor(frames[0].color, gray, cv::COLOR_BGR2GRAY);
  const int win = pgdvio::TrackerOptions{}.klt_window, levels = pgdvio::TrackerOptions{}.klt_levels;
  for (auto _ : state) {
    std::vector<cv::Mat> pyr;
    cv::buildOpticalFlowPyramid(gray, pyr, cv::Size(win, win), levels, state.range(0) != 0);
    benchmark::DoNotOptimize(pyr);
  }
}
BENCHMARK(BM_PyramidWithDerivatives)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_FastFullImage(benchmark::State& state) {
  cv::setNumThreads(1);
  const auto frames = load_frames();
  if (frames.empty()) {
    state.SkipWithError("fixture tum_fr1_desk_9frames absent");
    return;
  }
  cv::Mat gray;
  cv::cvtColor(frames[0].color, gray, cv::COLOR_BGR2GRAY);
  for (auto _ : state) {
    std::vector<cv::KeyPoint> kps;
    cv::FAST(gray, kps, pgdvio::TrackerOptions{}.fast_threshold, true);
    benchmark::DoNotOptimize(kps);
  }
}
BENCHMARK(BM_FastFullImage)->Unit(benchmark::kMillisecond);

}  // namespace
