// Monte-Carlo NEES of the whole image pipeline: the simulator renders colour and depth images
// (in memory, as `pgdvio simulate` would write them), and the Estimator runs on them exactly as
// `pgdvio run` does (FAST + KLT, depth look-up, depth rows, SLAM points, online noise). The
// feature-level tests (tests/estimator/test_nees_pipeline.cpp) skip the front end; this program
// measures the filter's consistency where the measurements have the errors real image
// processing makes (KLT drift, depth read across edges, the same surface frame after frame).
//
// The run and its alignment to the truth: tests/rendered_nees.hpp. NEES is averaged over the
// frames from `--skip` s after initialization on and over the seeds (3 is ideal).
//
//   bench_nees_rendered [--seeds 1-10] [--duration 20] [--width 320 --height 240]
//                       [--config FILE] [--mode points] [--scene FILE] [--skip 1] [--csv DIR]
//                       [--depth-check 1]   (the tracker's depth and pixel errors instead, no filter)
//                       [--area-samples N]  (sensors.camera.area_samples: texture samples per pixel)
//                       [--oracle-pixel SIGMA] [--oracle-depth SCALE]  (true pixels / depths
//                                            with white noise in place of the tracker's)
//                       [--oracle-for all|slam|msckf]  (which tracks get them)
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <opencv2/core/utility.hpp>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "pgdvio/estimator/estimator.hpp"
#include "pgdvio/io/config.hpp"
#include "pgdvio/points/point_tracker.hpp"
#include "pgdvio/points/triangulation.hpp"
#include "pgdvio/sim/scene.hpp"
#include "pgdvio/sim/simulation.hpp"
#include "pgdvio/sim/source.hpp"
#include "pgdvio/state/state.hpp"
#include "rendered_nees.hpp"
#include "test_scenes.hpp"

namespace pgdvio {
namespace {

struct Args {
  int seed_first = 1, seed_last = 10;
  double duration = 20.0;  ///< s of data per seed
  int width = 320, height = 240;
  std::string config, mode = "points", scene, csv;
  double skip = 1.0;  ///< s after initialization left out of the average
  bool depth_check = false;  ///< measure the tracker's depth errors instead (depth_check())
  int area_samples = 0;      ///< texture samples per pixel (sensors.camera.area_samples); 0 = the scene's
  testing::OracleOptions oracle;  ///< --oracle-pixel, --oracle-depth, --oracle-for
};

sim::Simulation make_simulation(const Args& a, std::int64_t seed) {
  sim::SimulationOverrides o;
  o.seed = seed;
  o.duration = a.duration;
  o.width = a.width;
  o.height = a.height;
  sim::Scene scene = a.scene.empty() ? sim::parse_scene(testing::handheld_room_scene("nees_room", 1, 1.0), "nees_room.yaml") : sim::load_scene(a.scene);
  if (a.area_samples > 0) scene.sensors.camera.area_samples = a.area_samples;
  return sim::Simulation(scene, o);
}

/// --depth-check: the tracker's depths against the ray cast of the true scene at the same
/// pixel (true pose and intrinsics): bias, spread, and how much of the error persists from one
/// frame to the next along a track (lag-1 correlation). And the pixel drift: the true
/// projection of the point under a track's first pixel against the tracked pixel, by track age.
void depth_check(const Args& a, const EstimatorOptions& opts, std::int64_t seed) {
  const sim::Simulation simulation = make_simulation(a, seed);
  const sim::SimulatedSource source(simulation);
  const CameraModel& cam = simulation.true_calibration().camera;
  PointTracker tracker(cam, opts.tracker);
  std::map<FeatureId, double> last;
  std::map<FeatureId, std::pair<Vec3, int>> first;  // the 3D point under a track's first pixel, its age
  std::map<int, std::array<double, 5>> by_age;       // n, Σex, Σey, Σe², Σ|e|² of the pixel error
  // Frame-to-frame step of the pixel error against the true image motion: a tracker that lags
  // (or leads) the motion shows a slope; an unbiased one a zero mean and slope.
  std::map<FeatureId, std::pair<Vec2, Vec2>> prev_err;  // last error and true projection per track
  std::map<int, std::vector<double>> norms_by_age;      // |e| per age bucket, for the quantiles
  std::array<double, 8> step{};                          // n, Σdx, Σdy, Σfx, Σfy, Σfx², Σfx·dx, Σ|d|²
  std::vector<std::pair<double, double>> steps_x;        // (true x motion, x step error) of every step
  // Which steps carry the mean: by the texture under the track's first pixel, the depth range
  // over its KLT window (max / min: a crease or depth edge) and how far off the track already
  // is. Per class: steps, steps off by 0.25 px or more, Σ x step error.
  std::map<FeatureId, sim::Texture> texture_of;
  std::map<std::string, std::array<double, 3>> classes;
  double n = 0, sum = 0, sum2 = 0, sumz = 0, sumz2 = 0, lag = 0, lag_n = 0, lag_e2 = 0;
  for (std::size_t k = 0; k < simulation.frame_count(); ++k) {
    const RgbdFrame fr = source.render_frame(k);
    const FrameObservations obs = tracker.track(fr);
    const sim::CameraMotion c = simulation.camera_at_frame(k);
    std::map<FeatureId, double> now;
    for (const PointObservation& p : obs.points) {
      // Pixel drift: the true projection of the point the track started on against the track.
      if (auto it = first.find(p.id); it != first.end()) {
        const Vec3 pc = c.R_CtoG.transpose() * (it->second.first - c.p_CinG);
        if (const auto q = cam.project(pc)) {
          const Vec2 e = p.pixel - *q;
          const int age = ++it->second.second;
          const int bucket = age < 30 ? age / 5 : age < 60 ? 6 : age < 120 ? 7 : 8;
          auto& b = by_age[bucket];
          norms_by_age[bucket].push_back(e.norm());
          b[0] += 1;
          b[1] += e.x();
          b[2] += e.y();
          b[3] += e.squaredNorm();
          if (const auto pe = prev_err.find(p.id); pe != prev_err.end()) {
            const Vec2 d = e - pe->second.first, f = *q - pe->second.second;
            step[0] += 1;
            step[1] += d.x();
            step[2] += d.y();
            step[3] += f.x();
            step[4] += f.y();
            step[5] += f.x() * f.x();
            step[6] += f.x() * d.x();
            step[7] += d.squaredNorm();
            steps_x.emplace_back(f.x(), d.x());
            const int half = opts.tracker.klt_window / 2;
            const int u = static_cast<int>(std::lround(p.pixel.x())), v = static_cast<int>(std::lround(p.pixel.y()));
            float zmin = 1e9f, zmax = 0.0f;
            for (int yy = std::max(0, v - half); yy <= std::min(fr.depth.rows - 1, v + half); ++yy)
              for (int xx = std::max(0, u - half); xx <= std::min(fr.depth.cols - 1, u + half); ++xx)
                if (const float z = fr.depth.at<float>(yy, xx); z > 0.0f) zmin = std::min(zmin, z), zmax = std::max(zmax, z);
            const double range = zmax / zmin;
            const std::string window = range < 1.05 ? "window depth range < 5 %"
                                       : range < 1.2 ? "window depth range 5-20 %" : "window depth range > 20 %";
            const std::string off = e.norm() < 0.5 ? "track off < 0.5 px" : e.norm() < 2.0 ? "track off 0.5-2 px" : "track off > 2 px";
            for (const std::string& key : {window, std::string("texture ") + sim::texture_name(texture_of[p.id]), off}) {
              auto& c2 = classes[key];
              c2[0] += 1;
              c2[1] += std::abs(d.x()) >= 0.25;
              c2[2] += d.x();
            }
          }
          prev_err[p.id] = {e, *q};
        }
      } else {
        const Vec3 r0 = c.R_CtoG * Vec3(p.uv_norm.x(), p.uv_norm.y(), 1.0);
        if (const auto hit = simulation.geometry().cast(c.p_CinG, r0)) {
          first[p.id] = {hit->p, 0};
          texture_of[p.id] = hit->texture;
        }
      }
      if (!p.has_depth()) continue;
      const Vec3 ray = c.R_CtoG * Vec3(p.uv_norm.x(), p.uv_norm.y(), 1.0);
      const auto hit = simulation.geometry().cast(c.p_CinG, ray);
      if (!hit) continue;
      const double z = (c.R_CtoG.transpose() * (hit->p - c.p_CinG)).z();
      const double e = p.depth - z, en = e / depth_sigma(z, opts.points.triangulation);
      ++n;
      sum += e;
      sum2 += e * e;
      sumz += en;
      sumz2 += en * en;
      now[p.id] = e;
      if (const auto it = last.find(p.id); it != last.end()) {
        lag += e * it->second;
        lag_e2 += e * e;
        ++lag_n;
      }
    }
    last = std::move(now);
  }
  std::printf("seed %lld: %.0f depths, error mean %.2f mm, RMS %.2f mm; over the model sigma: mean "
              "%.3f, RMS %.3f; lag-1 correlation %.2f\n",
              static_cast<long long>(seed), n, 1e3 * sum / n, 1e3 * std::sqrt(sum2 / n), sumz / n,
              std::sqrt(sumz2 / n), lag / lag_e2);
  const double sn = step[0], fx = step[3] / sn;
  std::printf("  frame-to-frame step of the pixel error: %.0f steps, mean (%.4f, %.4f) px, RMS %.3f px; "
              "true motion mean (%.3f, %.3f) px, slope of the x step on the x motion %.5f\n",
              sn, step[1] / sn, step[2] / sn, std::sqrt(step[7] / sn), fx, step[4] / sn,
              (step[6] / sn - fx * step[1] / sn) / (step[5] / sn - fx * fx));
  // The same robustly. A shortfall proportional to the motion would show in the median step
  // error growing with the motion; errors of a few steps that slip show apart from it.
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  std::vector<double> all;
  double small = 0.0, small_n = 0.0, big = 0.0;
  for (const auto& [fx_k, dx_k] : steps_x) {
    all.push_back(dx_k);
    if (std::abs(dx_k) < 0.25) {
      small += dx_k;
      ++small_n;
    } else {
      big += dx_k;
    }
  }
  std::printf("  x step error: median %.4f px; %.0f steps within 0.25 px, mean %.4f px; the %.0f beyond add %.4f px "
              "to the mean\n",
              median(all), small_n, small / small_n, sn - small_n, big / sn);
  for (const auto& [key, c2] : classes)
    std::printf("  %-26s %6.0f steps (%4.1f %%), %4.1f %% off by >= 0.25 px, mean x step error %.4f px, adding %.4f px "
                "to the mean\n",
                key.c_str(), c2[0], 100.0 * c2[0] / sn, 100.0 * c2[1] / c2[0], c2[2] / c2[0], c2[2] / sn);
  const double edges[] = {-1e9, -2.0, -1.0, -0.5, -0.25, 0.25, 0.5, 1.0, 2.0, 1e9};
  for (int bin = 0; bin + 1 < 10; ++bin) {
    std::vector<double> e, f;
    for (const auto& [fx_k, dx_k] : steps_x)
      if (fx_k >= edges[bin] && fx_k < edges[bin + 1]) {
        e.push_back(dx_k);
        f.push_back(fx_k);
      }
    if (e.size() < 20) continue;
    std::printf("  x motion in [%.2f, %.2f) px: %zu steps, median motion %.3f px, median x step error %.4f px\n",
                std::max(edges[bin], -99.0), std::min(edges[bin + 1], 99.0), e.size(), median(f), median(e));
  }
  for (auto& [age, b] : by_age) {
    std::vector<double>& v = norms_by_age[age];
    const auto quantile = [&](double q) {
      auto at = v.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1));
      std::nth_element(v.begin(), at, v.end());
      return *at;
    };
    const int lo = age < 6 ? 5 * age : age == 6 ? 30 : age == 7 ? 60 : 120;
    const int hi = age < 6 ? 5 * age + 4 : age == 6 ? 59 : age == 7 ? 119 : 9999;
    std::printf("  track age %d-%d frames: %.0f pixels, error mean (%.3f, %.3f) px, RMS %.3f px, |error| median "
                "%.3f px, 90th percentile %.3f px, 99th %.3f px\n",
                lo, hi, b[0], b[1] / b[0], b[2] / b[0], std::sqrt(b[3] / b[0]), quantile(0.5),
                quantile(0.9), quantile(0.99));
  }
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "%s needs a value\n", k.c_str());
      std::exit(2);
    }
    const std::string v = argv[++i];
    if (k == "--seeds") {
      const auto dash = v.find('-');
      a.seed_first = std::stoi(v.substr(0, dash));
      a.seed_last = dash == std::string::npos ? a.seed_first : std::stoi(v.substr(dash + 1));
    } else if (k == "--duration") a.duration = std::stod(v);
    else if (k == "--width") a.width = std::stoi(v);
    else if (k == "--height") a.height = std::stoi(v);
    else if (k == "--config") a.config = v;
    else if (k == "--mode") a.mode = v;
    else if (k == "--scene") a.scene = v;
    else if (k == "--skip") a.skip = std::stod(v);
    else if (k == "--csv") a.csv = v;
    else if (k == "--depth-check") a.depth_check = v == "1";
    else if (k == "--area-samples") a.area_samples = std::stoi(v);
    else if (k == "--oracle-pixel") a.oracle.pixel = std::stod(v);
    else if (k == "--oracle-depth") a.oracle.depth = std::stod(v);
    else if (k == "--oracle-for") a.oracle.tracks = v;
    else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      std::exit(2);
    }
  }
  return a;
}

}  // namespace
}  // namespace pgdvio

int main(int argc, char** argv) {
  using namespace pgdvio;
  const Args a = parse(argc, argv);
  cv::setNumThreads(1);  // deterministic, and one core per run on the shared machine
  EstimatorOptions opts;
  if (!a.config.empty()) load_estimator_options(load_config(a.config), opts);
  opts.mode = a.mode;
  if (a.depth_check) {
    for (int s = a.seed_first; s <= a.seed_last; ++s) depth_check(a, opts, s);
    return 0;
  }
  double pos = 0.0, ori = 0.0;
  int n = 0;
  for (int s = a.seed_first; s <= a.seed_last; ++s) {
    std::ofstream csv;
    if (!a.csv.empty()) csv.open(a.csv + "/seed" + std::to_string(s) + ".csv");
    const testing::RenderedNeesResult r =
        testing::rendered_nees(make_simulation(a, s), opts, a.oracle, a.skip, a.csv.empty() ? nullptr : &csv);
    const double k = r.samples ? 1.0 / r.samples : 0.0;
    std::printf("seed %d: %d samples, NEES position %.2f, orientation %.2f; final position error "
                "%.1f mm (sigma %.1f), yaw %.3f deg (sigma %.3f); NEES velocity %.2f, gyro bias "
                "%.2f, accel bias %.2f\n",
                s, r.samples, k * r.nees_pos, k * r.nees_ori, 1e3 * r.final_pos_err,
                1e3 * r.final_pos_sigma, r.final_yaw_err, r.final_yaw_sigma, k * r.nees_vel,
                k * r.nees_bg, k * r.nees_ba);
    std::fflush(stdout);
    pos += r.nees_pos;
    ori += r.nees_ori;
    n += r.samples;
  }
  std::printf("average NEES over %d seeds (%d samples, %.0f s, %dx%d, %s): position %.2f, "
              "orientation %.2f\n",
              a.seed_last - a.seed_first + 1, n, a.duration, a.width, a.height, a.mode.c_str(),
              n ? pos / n : 0.0, n ? ori / n : 0.0);
  return 0;
}
