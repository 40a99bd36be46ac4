// Rendering speed of the simulator: 640x480 RGB-D with colour and depth noise, one core,
// along each built-in scene's trajectory. Target: >= 60 frames/s.
#include <benchmark/benchmark.h>

#include <string>

#include "pgdvio/sim/renderer.hpp"
#include "pgdvio/sim/simulation.hpp"

namespace {

void render_scene(benchmark::State& state, const char* name) {
  const pgdvio::sim::Simulation sim(
      pgdvio::sim::load_scene(std::string(PGDVIO_SOURCE_DIR) + "/scenes/" + name + ".yaml"));
  const pgdvio::sim::Renderer r(sim.geometry(), sim.true_calibration().camera, sim.scene().sensors, 1);
  std::size_t k = 0;
  for (auto _ : state) {
    // Walk the whole trajectory in steps so every part of the scene is measured.
    const std::size_t frame = (k * 37) % sim.frame_count();
    const pgdvio::sim::CameraMotion m = sim.camera_at_frame(frame);
    pgdvio::sim::RenderedFrame f = r.render(m.R_CtoG, m.p_CinG, frame);
    benchmark::DoNotOptimize(f.color.data);
    ++k;
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK_CAPTURE(render_scene, corridor_loop, "corridor-loop")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(render_scene, office, "office")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(render_scene, apartment, "apartment")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(render_scene, twin_rooms, "twin-rooms")->Unit(benchmark::kMillisecond)->UseRealTime();
