// `pgdvio info`: what a dataset holds, read through the same source `run` uses. It streams the
// whole sequence (every image decoded), so it also checks the files and shows peak memory staying
// flat on long sequences.
#include <cstdio>
#include <memory>
#include <opencv2/core.hpp>
#include <iostream>
#include <string>

#include "command.hpp"
#include "pgdvio/io/config.hpp"
#include "pgdvio/io/dataset.hpp"

namespace pgdvio::app {
namespace {

struct InfoArgs {
  std::string dataset;
  std::string config;
  bool calibration_only = false;
};

struct StreamSummary {
  long frames = 0;
  long imu = 0;
  Timestamp first_frame = 0, last_frame = 0, first_imu = 0, last_imu = 0;
  int width = 0, height = 0, channels = 0;
  double valid_depth = 0.0;  // fraction of pixels with depth, summed over frames
};

void add_event(const SensorEvent& ev, StreamSummary& s) {
  if (const auto* f = std::get_if<RgbdFrame>(&ev)) {
    if (s.frames == 0) {
      s.first_frame = f->t;
      s.width = f->color.cols;
      s.height = f->color.rows;
      s.channels = f->color.channels();
    }
    s.last_frame = f->t;
    s.valid_depth += static_cast<double>(cv::countNonZero(f->depth > 0.0f)) /
                     static_cast<double>(f->depth.total());
    ++s.frames;
    return;
  }
  const auto& m = std::get<ImuSample>(ev);
  if (s.imu == 0) s.first_imu = m.t;
  s.last_imu = m.t;
  ++s.imu;
}

double rate(long n, Timestamp a, Timestamp b) {
  return n > 1 && b > a ? (n - 1) / ns_to_seconds(b - a) : 0.0;
}

void print_calibration(const SensorCalibration& c) {
  const CameraModel& k = c.camera;
  std::printf("camera        %dx%d  fx %.4f fy %.4f cx %.4f cy %.4f\n", k.width, k.height, k.fx,
              k.fy, k.cx, k.cy);
  if (k.distortion == DistortionModel::kEquidistant) {
    std::printf("distortion    equidistant k1 %.6g k2 %.6g k3 %.6g k4 %.6g\n", k.k1, k.k2, k.k3, k.k4);
  } else {
    std::printf("distortion    radtan k1 %.6g k2 %.6g p1 %.6g p2 %.6g k3 %.6g\n", k.k1, k.k2, k.p1, k.p2, k.k3);
  }
  const Eigen::Matrix3d& R = c.R_ItoC;
  for (int r = 0; r < 3; ++r) {
    std::printf("%s [% .6f % .6f % .6f]  p_IinC[%d] % .6f m\n", r == 0 ? "R_ItoC       " : "             ",
                R(r, 0), R(r, 1), R(r, 2), r, c.p_IinC(r));
  }
  std::printf("time offset   %.6f s (t_imu = t_cam + offset)\n", ns_to_seconds(c.time_offset));
  std::printf("imu noise     gyro %.3g rad/s/rtHz (walk %.3g), accel %.3g m/s^2/rtHz (walk %.3g), "
              "%.0f Hz\n",
              c.imu.gyro_noise, c.imu.gyro_walk, c.imu.accel_noise, c.imu.accel_walk,
              c.imu.rate_hz);
  std::printf("gravity       %.4f m/s^2\n", c.gravity);
}

void print_stream(const StreamSummary& s) {
  std::printf("frames        %ld", s.frames);
  if (s.frames > 0) {
    std::printf("  %dx%d %s  %.3f .. %.3f s  %.2f Hz  depth valid %.1f%%", s.width, s.height,
                s.channels == 1 ? "mono" : "colour", ns_to_seconds(s.first_frame),
                ns_to_seconds(s.last_frame), rate(s.frames, s.first_frame, s.last_frame),
                100.0 * s.valid_depth / s.frames);
  }
  std::printf("\nimu samples   %ld", s.imu);
  if (s.imu > 0) {
    std::printf("  %.3f .. %.3f s  %.2f Hz", ns_to_seconds(s.first_imu), ns_to_seconds(s.last_imu),
                rate(s.imu, s.first_imu, s.last_imu));
  }
  const Timestamp a = s.frames && s.imu ? std::min(s.first_frame, s.first_imu)
                                        : (s.frames ? s.first_frame : s.first_imu);
  const Timestamp b = std::max(s.last_frame, s.last_imu);
  std::printf("\nduration      %.3f s\n", ns_to_seconds(b - a));
}

int run_info(const InfoArgs& a) {
  const Config config = a.config.empty() ? Config{} : load_config(a.config);
  const DatasetKind kind = detect_dataset(a.dataset, config.dataset.format);
  std::unique_ptr<DatasetSource> src = open_dataset(a.dataset, config);
  // Stream first, print after: a dataset that fails half-way prints only its error line.
  StreamSummary s;
  if (!a.calibration_only)
    while (auto ev = src->next()) add_event(*ev, s);
  std::printf("dataset       %s (%s)\n", a.dataset.c_str(), dataset_kind_name(kind));
  for (const std::string& note : dataset_notes(a.dataset, config)) std::printf("found         %s\n", note.c_str());
  if (auto gt = find_groundtruth(a.dataset)) std::printf("ground truth  %s\n", gt->c_str());
  print_calibration(src->calibration());
  if (!a.calibration_only) print_stream(s);
  return 0;
}

}  // namespace

Command make_info_command(CLI::App& parent) {
  auto args = std::make_shared<InfoArgs>();
  Command c;
  c.app = parent.add_subcommand(
      "info", "Read a dataset through its source and print the stream summary and calibration");
  c.app->add_option("--dataset", args->dataset, "CID-SIMS folder, TUM RGB-D folder, ROS1 or RealSense .bag, ROS 2 .db3/.mcap or bag folder")
      ->required();
  c.app->add_option("--config", args->config,
                    "YAML config (docs/config.md), e.g. config/vcu_rvi.yaml for VCU-RVI bags")
      ->check(CLI::ExistingFile);
  c.app->add_flag("--calibration-only", args->calibration_only,
                  "print the calibration without streaming the sequence");
  c.run = [args] { return run_info(*args); };
  return c;
}

}  // namespace pgdvio::app
