// `pgdvio simulate`: renders a scene into a CID-SIMS folder with complete ground truth.
#include <limits>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <unistd.h>

#include "command.hpp"
#include "output_guard.hpp"
#include "pgdvio/core/error.hpp"
#include "pgdvio/sim/scene.hpp"
#include "pgdvio/sim/simulation.hpp"
#include "pgdvio/sim/writer.hpp"

namespace pgdvio::app {

namespace {

namespace fs = std::filesystem;

/// One-line progress bar with rate and ETA on stderr (redrawn in place on a terminal).
class ProgressBar {
 public:
  explicit ProgressBar(std::string what) : what_(std::move(what)), start_(Clock::now()), tty_(isatty(2)) {}
  void update(std::size_t done, std::size_t total) {
    const double el = std::chrono::duration<double>(Clock::now() - start_).count();
    if (done < total && el - last_ < (tty_ ? 0.2 : 5.0)) return;
    last_ = el;
    const double rate = el > 0 ? done / el : 0.0;
    const double eta = rate > 0 ? (total - done) / rate : 0.0;
    const int width = 30, fill = total ? static_cast<int>(width * done / total) : width;
    std::fprintf(stderr, "%s%s [%s%s] %zu/%zu frames  %.1f frames/s  ETA %.0f s%s", tty_ ? "\r" : "",
                 what_.c_str(), std::string(fill, '#').c_str(), std::string(width - fill, '.').c_str(), done,
                 total, rate, eta, tty_ ? "" : "\n");
    if (tty_ && done == total) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  using Clock = std::chrono::steady_clock;
  std::string what_;
  Clock::time_point start_;
  bool tty_;
  double last_ = -1e9;
};

/// An existing output folder is replaced only when it is empty or a previous simulation.
void check_output(const fs::path& out) {
  std::error_code ec;
  if (!fs::exists(out, ec)) return;
  if (!fs::is_directory(out, ec)) throw InputError(out.string(), 0, "exists and is not a folder");
  if (!fs::is_empty(out, ec) && !fs::exists(out / "associations.txt", ec))
    throw InputError(out.string(), 0, "folder is not empty and holds no earlier simulation");
}

struct Args {
  std::string scene, out;
  std::int64_t seed = -1;
  double duration = -1.0;
  int width = 0, height = 0;
  std::string sensors;  ///< sensor preset replacing the scene's (sensor_presets.hpp)
  int threads = 0;      ///< render + encode threads, 0 = one per core
};

int run(const Args& a) {
  sim::SimulationOverrides o;
  o.seed = a.seed;
  o.duration = a.duration;
  o.width = a.width;
  o.height = a.height;
  const fs::path out(a.out);
  check_output(out);
  const sim::Simulation simulation(sim::load_scene(a.scene, a.sensors), o);
  // Write next to the target and move it into place only when complete.
  const fs::path tmp = out.string() + ".partial";
  OutputGuard guard;
  std::error_code ec;
  fs::remove_all(tmp, ec);
  guard.track(tmp);
  ProgressBar bar("simulate " + simulation.scene().name);
  sim::write_cid_sims(simulation, tmp.string(), [&](std::size_t d, std::size_t t) { bar.update(d, t); },
                      a.threads);
  fs::remove_all(out, ec);
  fs::rename(tmp, out, ec);
  if (ec) throw InputError(out.string(), 0, "cannot move the output into place: " + ec.message());
  guard.commit();
  std::cout << "wrote " << simulation.frame_count() << " frames, " << simulation.imu().size()
            << " IMU samples, path "
            << simulation.trajectory().path_length(simulation.t_begin(), simulation.t_end()) << " m to " << out.string() << "\n";
  return 0;
}

}  // namespace

Command make_simulate_command(CLI::App& parent) {
  auto args = std::make_shared<Args>();
  Command c;
  c.app = parent.add_subcommand("simulate", "Render a scene into a CID-SIMS folder (RGB-D + IMU + ground truth)");
  c.app->add_option("--scene", args->scene, "scene file (YAML, docs/scene-format.md)")->required()->check(CLI::ExistingFile);
  c.app->add_option("--out", args->out, "output folder (CID-SIMS layout)")->required();
  c.app->add_option("--seed", args->seed, "random seed (default: the scene's)")->check(CLI::Range(std::int64_t{0}, std::numeric_limits<std::int64_t>::max()));
  c.app->add_option("--duration", args->duration, "seconds to simulate (default: the whole trajectory)")
      ->check(CLI::Range(1e-3, 1e7));
  c.app->add_option("--width", args->width, "image width, pixels (intrinsics scale)")->check(CLI::Range(16, 8192));
  c.app->add_option("--height", args->height, "image height, pixels (intrinsics scale)")->check(CLI::Range(16, 8192));
  c.app->add_option("--sensors", args->sensors,
                    "sensor preset: exact, kinect_v1, realsense_d455 (the scene's explicit sensors keys still apply)");
  c.app->add_option("--threads", args->threads,
                    "threads rendering and encoding the images (default 0: one per core; the output is the same)")
      ->check(CLI::Range(0, 256));
  c.run = [args] { return run(*args); };
  return c;
}

}  // namespace pgdvio::app
