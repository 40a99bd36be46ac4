// PNG cost per frame (one colour and one depth image, 640x480), one core: decoding with OpenCV
// (cv::imdecode, libpng + zlib: what `pgdvio run` used) against pgdvio's decoder (src/io/png,
// libdeflate), on the real TUM fr1/rpy frames, on simulator frames as cv::imwrite wrote them
// (`simulate` before) and as png::encode writes them (`simulate` now); and encoding a rendered
// frame both ways. CPU time per iteration is the cost of one frame; `bytes` its two files.
//   build/bench/bench_io --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "pgdvio/png/png_decoder.hpp"
#include "pgdvio/png/png_encoder.hpp"
#include "pgdvio/sim/renderer.hpp"
#include "pgdvio/sim/simulation.hpp"

namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<unsigned char>;

struct Frame {
  cv::Mat color, depth_mm;  ///< rendered images (simulator frames only)
  Bytes color_png, depth_png;
};

std::vector<Bytes> read_pngs(const fs::path& dir, std::size_t n) {
  std::vector<fs::path> files;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".png") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<Bytes> out;
  for (std::size_t i = 0; i < std::min(n, files.size()); ++i) {
    std::ifstream in(files[i], std::ios::binary);
    out.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  return out;
}

/// The first 30 colour and depth images of TUM fr1/rpy (empty without ../shared/data).
const std::vector<Frame>& tum_frames() {
  static const std::vector<Frame> frames = [] {
    const fs::path root = fs::path(PGDVIO_SHARED_DATA) / "tum_fr1_rpy_last150";
    const std::vector<Bytes> c = read_pngs(root / "rgb", 30), d = read_pngs(root / "depth", 30);
    std::vector<Frame> f(std::min(c.size(), d.size()));
    for (std::size_t i = 0; i < f.size(); ++i) f[i].color_png = c[i], f[i].depth_png = d[i];
    return f;
  }();
  return frames;
}

/// 20 rendered frames spread along the office scene's trajectory.
const std::vector<Frame>& rendered_frames() {
  static const std::vector<Frame> frames = [] {
    const pgdvio::sim::Simulation sim(pgdvio::sim::load_scene(std::string(PGDVIO_SOURCE_DIR) + "/scenes/office.yaml"));
    const pgdvio::sim::Renderer r(sim.geometry(), sim.true_calibration().camera, sim.scene().sensors, 1);
    std::vector<Frame> f(20);
    for (std::size_t i = 0; i < f.size(); ++i) {
      const std::size_t k = i * sim.frame_count() / f.size();
      const pgdvio::sim::CameraMotion m = sim.camera_at_frame(k);
      const pgdvio::sim::RenderedFrame img = r.render(m.R_CtoG, m.p_CinG, k);
      f[i].color = img.color;
      img.depth.convertTo(f[i].depth_mm, CV_16UC1, 1000.0);
    }
    return f;
  }();
  return frames;
}

/// The rendered frames as PNG files: by OpenCV with its defaults (filter < 0: what `simulate`
/// wrote before) or by png::encode(filter, level).
std::vector<Frame> encoded_frames(int filter, int level) {
  std::vector<Frame> f = rendered_frames();
  for (Frame& x : f) {
    if (filter < 0) {
      cv::imencode(".png", x.color, x.color_png);
      cv::imencode(".png", x.depth_mm, x.depth_png);
    } else {
      x.color_png = pgdvio::png::encode(x.color, {filter, level});
      x.depth_png = pgdvio::png::encode(x.depth_mm, {filter, level});
    }
  }
  return f;
}

cv::Mat decode_with(const Bytes& b, bool ours) {
  if (!ours) return cv::imdecode(b, cv::IMREAD_UNCHANGED);
  pgdvio::png::DecodeResult r = pgdvio::png::decode(b.data(), b.size());
  return r.image;  // empty if declined: the benchmark checks below
}

/// Decodes frame after frame, colour and depth: CPU per iteration = one frame's decoding.
/// filter -2: the TUM frames; -1: simulator frames written by OpenCV; 0-4: by png::encode.
void decode_frames(benchmark::State& state, int filter, int level, bool ours) {
  // Loaded here, not at registration: the scene loader's statics are ready by now.
  const std::vector<Frame> frames = filter == -2 ? tum_frames() : encoded_frames(filter, level);
  if (frames.empty()) return state.SkipWithError("no frames (../shared/data missing?)");
  for (const Frame& f : frames)
    if (decode_with(f.color_png, ours).empty() || decode_with(f.depth_png, ours).empty())
      return state.SkipWithError("a frame did not decode");
  std::size_t i = 0, bytes = 0;
  for (auto _ : state) {
    const Frame& f = frames[i++ % frames.size()];
    cv::Mat c = decode_with(f.color_png, ours), d = decode_with(f.depth_png, ours);
    benchmark::DoNotOptimize(c.data);
    benchmark::DoNotOptimize(d.data);
    bytes += f.color_png.size() + f.depth_png.size();
  }
  state.counters["bytes"] = static_cast<double>(bytes) / static_cast<double>(std::max<std::size_t>(i, 1));
}

/// Encodes frame after frame: OpenCV's defaults (filter level -1) or png::encode(filter, level).
void encode_frames(benchmark::State& state, int filter, int level) {
  const std::vector<Frame>& frames = rendered_frames();
  std::size_t i = 0, bytes = 0;
  for (auto _ : state) {
    const Frame& f = frames[i++ % frames.size()];
    Bytes c, d;
    if (filter < 0) {
      cv::imencode(".png", f.color, c);
      cv::imencode(".png", f.depth_mm, d);
    } else {
      c = pgdvio::png::encode(f.color, {filter, level});
      d = pgdvio::png::encode(f.depth_mm, {filter, level});
    }
    benchmark::DoNotOptimize(c.data());
    bytes += c.size() + d.size();
  }
  state.counters["bytes"] = static_cast<double>(bytes) / static_cast<double>(std::max<std::size_t>(i, 1));
}

}  // namespace

BENCHMARK_CAPTURE(decode_frames, tum_opencv, -2, 0, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(decode_frames, tum_pgdvio, -2, 0, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(decode_frames, sim_cvwritten_opencv, -1, 0, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(decode_frames, sim_cvwritten_pgdvio, -1, 0, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(decode_frames, sim_sub_level1_opencv, 1, 1, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(decode_frames, sim_sub_level1_pgdvio, 1, 1, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(decode_frames, sim_sub_level2_pgdvio, 1, 2, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(decode_frames, sim_sub_level4_pgdvio, 1, 4, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(decode_frames, sim_up_level1_pgdvio, 2, 1, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(decode_frames, sim_paeth_level1_pgdvio, 4, 1, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(decode_frames, sim_none_level1_pgdvio, 0, 1, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(encode_frames, opencv_default, -1, -1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(encode_frames, pgdvio_sub_level1, 1, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(encode_frames, pgdvio_sub_level2, 1, 2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(encode_frames, pgdvio_sub_level4, 1, 4)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(encode_frames, pgdvio_up_level1, 2, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(encode_frames, pgdvio_paeth_level1, 4, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(encode_frames, pgdvio_none_level1, 0, 1)->Unit(benchmark::kMillisecond);
