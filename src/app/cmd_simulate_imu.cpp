// `pgdvio simulate-imu`: noisy IMU readings consistent with a recorded trajectory (TUM or
// EuRoC csv), in the trajectory's own body frame with zero time offset.
#include <limits>
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iostream>

#include "command.hpp"
#include "output_guard.hpp"
#include "pgdvio/core/error.hpp"
#include "pgdvio/io/trajectory.hpp"
#include "pgdvio/sim/imu_synthesis.hpp"
#include "pgdvio/sim/writer.hpp"

namespace pgdvio::app {

namespace {

namespace fs = std::filesystem;

struct ImuArgs {
  std::string trajectory, out;
  double rate = 200.0;
  std::int64_t seed = 1;
  double knot_spacing = 0.1;
};

int run_simulate_imu(const ImuArgs& a) {
  TrajectoryReadOptions ro;
  ro.keep_first_duplicate = true;  // TUM's own fr2/desk repeats a stamp
  const pgdvio::Trajectory in = read_trajectory(a.trajectory, ro);
  if (in.size() < 4) throw InputError(a.trajectory, 0, "need at least 4 poses to fit a curve");
  sim::TrajectoryFitOptions fo;
  fo.knot_spacing = a.knot_spacing;
  const sim::TrajectoryFit fit = sim::fit_trajectory(in.stamps, in.p_BinW, in.q_BtoW, fo);
  sim::ImuOptions io;
  io.rate_hz = a.rate;
  const sim::SyntheticImu imu = sim::synthesize_imu(fit.trajectory, in.stamps.front(), in.stamps.back(), io,
                                                    Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 9.81,
                                                    sim::stream_seed(static_cast<std::uint64_t>(a.seed), "imu"));
  const fs::path out(a.out), tmp = a.out + ".partial";
  OutputGuard guard;
  guard.track(tmp);
  {
    std::ofstream f(tmp);
    if (!f) throw InputError(tmp.string(), 0, "cannot create file");
    f << "# t gx gy gz ax ay az (body frame of " << fs::path(a.trajectory).filename().string()
      << ", zero time offset; s, rad/s, m/s^2)\n";
    for (const ImuSample& s : imu.samples)
      f << fmt::format("{} {:.9f} {:.9f} {:.9f} {:.9f} {:.9f} {:.9f}\n", seconds_text(s.t), s.gyro.x(), s.gyro.y(),
                       s.gyro.z(), s.accel.x(), s.accel.y(), s.accel.z());
    f.close();
    if (!f) throw InputError(tmp.string(), 0, "write failed");
  }
  std::error_code ec;
  fs::rename(tmp, out, ec);
  if (ec) throw InputError(out.string(), 0, "cannot write: " + ec.message());
  guard.commit();
  std::cerr << fmt::format("fit of {} poses: position rms {:.2f} mm (max {:.2f}), rotation rms {:.3f} deg (max {:.3f})\n",
                           in.size(), fit.rms_position * 1e3, fit.max_position * 1e3, fit.rms_rotation_deg,
                           fit.max_rotation_deg);
  std::cout << "wrote " << imu.samples.size() << " IMU samples to " << out.string() << "\n";
  return 0;
}

}  // namespace

Command make_simulate_imu_command(CLI::App& parent) {
  auto args = std::make_shared<ImuArgs>();
  Command c;
  c.app = parent.add_subcommand("simulate-imu", "Synthesize noisy IMU readings that follow a recorded trajectory");
  c.app->add_option("--trajectory", args->trajectory, "trajectory (TUM: t tx ty tz qx qy qz qw; or EuRoC csv); gravity along -z")
      ->required()
      ->check(CLI::ExistingFile);
  c.app->add_option("--out", args->out, "output imu.txt (t gx gy gz ax ay az)")->required();
  c.app->add_option("--rate", args->rate, "IMU rate, Hz")->check(CLI::Range(1.0, 10000.0))->capture_default_str();
  c.app->add_option("--seed", args->seed, "random seed for noise and biases")->check(CLI::Range(std::int64_t{0}, std::numeric_limits<std::int64_t>::max()))->capture_default_str();
  c.app->add_option("--knot-spacing", args->knot_spacing, "B-spline knot spacing of the fit, s")
      ->check(CLI::Range(0.005, 10.0))
      ->capture_default_str();
  c.run = [args] { return run_simulate_imu(*args); };
  return c;
}

}  // namespace pgdvio::app
