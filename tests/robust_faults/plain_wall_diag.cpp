// The measurements behind docs/robustness.md, "What the plain wall's error is made of": the
// plain-wall drive of test_faults (plain_wall_scene.hpp, 20 s, 320x240) rendered and run in
// process, one line per frame.
//
//   plain_wall_diag state  plain|noise SEED [OPTION...]   the estimator's IMU state against the truth
//   plain_wall_diag tracks plain|noise SEED [OPTION...]   the tracker's tracks against the geometry
//   (OPTION dump=T0:T1: also one `##` line per continued observation between those times)
//
// state: errors (estimate − truth) of position, velocity, tilt and accelerometer bias in the
// scene's axes (x towards the plain wall, y along it), after fixing position and yaw at 3.5 s
// (in the still start); times are IMU-clock stamps, as in `pgdvio run --state-log`'s state.txt; the filter's 3σ of each; the NEES of orientation, position, velocity
// and accelerometer bias (3 dof each, from the covariance's blocks); whether the frame had a
// visual update, the yaw error (deg), and the NEES of single components (1 dof, e²/σ²: position
// and velocity along the wall, tilt about the wall's normal x, accelerometer bias along the
// wall, yaw); then the `# blank` lines (decompose_blank below); the last line the RMSE ATE
// (se3, camera positions, as test_faults). OPTIONs change one estimator default each:
// reference_align, no_fej, no_slam, gate_0.99, fixed_calibration, max_reprojection_2.5,
// no_depth_rows, slam_drift_0.5, planes (estimator.mode), or KEY=VALUE for any bool, int or
// double estimator option by its dotted path (e.g. tracker.klt_window=21, tracker.reference_align=true);
// area_samples=N renders both walls with N texture samples per pixel (sensors.camera.area_samples).
// oracle_pixel=S, oracle_depth=F (with oracle_from=T0, oracle_to=T1, oracle_tracks=all|slam|msckf):
// the true pixel (plus white noise of S px) or depth (plus F x the depth model's sigma) of each
// track's first surface point in place of the tracker's, on the frames within [T0, T1] s;
// oracle_min_x=X: only for the tracks whose first surface point has x >= X (the plain wall is at
// x = 10 m, so e.g. 9.7 takes the floor/wall corner's tracks and the wall's).
//
// tracks: the same tracker the estimator runs (its options as given; the true motion for its
// rolling-shutter and depth-time compensation, which are off or unused on these images). Each track's first pixel is cast into the scene from the true camera;
// every later observation is compared with that point's projection (how far the track drifted
// from the surface point it started on), and each depth with the true depth along its ray.
#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "pgdvio/estimator/estimator.hpp"
#include "pgdvio/eval/alignment.hpp"
#include "pgdvio/sim/simulation.hpp"
#include "pgdvio/sim/source.hpp"
#include "plain_wall_scene.hpp"
#include "rendered_nees.hpp"
#include "track_drift.hpp"

namespace pgdvio {
namespace {

Vec3 log_so3(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

double nees(const Vec3& e, const Mat3& P) { return e.dot(P.ldlt().solve(e)); }
/// The NEES of one component (1 dof: a consistent filter averages 1).
double nees1(const Vec3& e, const Mat3& P, int i) { return e(i) * e(i) / P(i, i); }

/// One frame's state error in the scene's axes (orientation as the global-frame rotation
/// error φ, R̂_ItoG = Exp(φ) R_ItoG; biases in {I}) and the covariance blocks.
struct FrameError {
  double t = 0.0;
  Timestamp t_ns = 0;
  bool visual = false;
  Vec3 e_p, e_v, e_th, e_ba, e_ba_I, e_bg_I;  // e_ba in the scene's axes, e_ba_I, e_bg_I in {I}
  Mat3 P_p, P_v, P_th, P_ba;
};

/// The longest stretch without a visual update, and what the state error at its start makes of
/// the position error along the wall (y) by the end of it and later, term by term: from the
/// linearized error dynamics along the true motion, δp̈ = φ × f_G − R δb_a, φ̇ = −R δb_g (f_G
/// the true specific force in the scene's axes), starting from the errors of the last frame
/// with a visual update. Terms: the velocity error × time; the accelerometer-bias error; the
/// tilt (φ_x, φ_y) × f_G (mostly −φ_x·g along y); the yaw φ_z × f_G (the horizontal specific
/// force of the turn); the gyroscope-bias error's growth of φ. After the first update the
/// actual error is split into its propagation (∫ e_v dt, trapezoidal between frames) and the
/// updates' jumps (the rest).
void decompose_blank(const sim::Simulation& simulation, const std::vector<FrameError>& frames) {
  std::size_t best0 = 0, best1 = 0;
  for (std::size_t i = 0, last = 0; i < frames.size(); ++i) {
    if (!frames[i].visual) continue;
    if (i > last + 1 && frames[i].t - frames[last].t > frames[best1].t - frames[best0].t) {
      best0 = last;
      best1 = i;
    }
    last = i;
  }
  if (best1 == 0) return;
  const FrameError& f0 = frames[best0];
  const SensorCalibration& c = simulation.true_calibration();
  std::printf("# blank: last visual update %.3f s, next %.3f s (%.2f s); at its start e_p y %+.4f, e_v y %+.4f m/s, "
              "tilt x %+.5f rad, yaw %+.5f rad, e_ba(scene) y %+.4f m/s^2\n",
              f0.t, frames[best1].t, frames[best1].t - f0.t, f0.e_p.y(), f0.e_v.y(), f0.e_th.x(), f0.e_th.z(),
              (simulation.imu_state_at(f0.t_ns).R_ItoG * f0.e_ba_I).y());
  std::printf("# blank t | y actual-since-start | v0*dt ba tilt yaw bg sum | v_y actual, model | NEES1 p_y v_y tilt_x ba_y yaw"
              " | after the return: y propagated, update jumps (since the first update)\n");
  // Integrate the model on a 1 ms grid, reporting at every frame time after the start.
  const double h = 1e-3;
  Vec3 phi_bg = Vec3::Zero();  // φ's growth from the gyroscope bias error
  Vec3 v_ba = Vec3::Zero(), p_ba = Vec3::Zero(), v_tilt = Vec3::Zero(), p_tilt = Vec3::Zero();
  Vec3 v_yaw = Vec3::Zero(), p_yaw = Vec3::Zero(), v_bg = Vec3::Zero(), p_bg = Vec3::Zero();
  const Vec3 tilt0(f0.e_th.x(), f0.e_th.y(), 0.0), yaw0(0.0, 0.0, f0.e_th.z());
  double t = f0.t, prop = 0.0, jumps = 0.0;
  for (std::size_t k = best0 + 1; k < frames.size(); ++k) {
    const FrameError& f = frames[k];
    while (t + h <= f.t + 1e-9) {
      const double tm = t + 0.5 * h;  // midpoint rule
      const sim::ImuKinematics m = simulation.trajectory().imu_at(f0.t_ns + seconds_to_ns(tm - f0.t), c.R_ItoC, c.p_IinC, c.gravity);
      const Vec3 f_G = m.R_ItoG * m.accel;
      const Vec3 a_ba = -m.R_ItoG * f0.e_ba_I, a_tilt = tilt0.cross(f_G), a_yaw = yaw0.cross(f_G);
      const Vec3 phi_bg_mid = phi_bg - 0.5 * h * m.R_ItoG * f0.e_bg_I, a_bg = phi_bg_mid.cross(f_G);
      phi_bg -= h * m.R_ItoG * f0.e_bg_I;
      p_ba += h * v_ba + 0.5 * h * h * a_ba;
      v_ba += h * a_ba;
      p_tilt += h * v_tilt + 0.5 * h * h * a_tilt;
      v_tilt += h * a_tilt;
      p_yaw += h * v_yaw + 0.5 * h * h * a_yaw;
      v_yaw += h * a_yaw;
      p_bg += h * v_bg + 0.5 * h * h * a_bg;
      v_bg += h * a_bg;
      t += h;
    }
    const double dt = f.t - f0.t;
    const double v0 = f0.e_v.y() * dt;
    const double sum = v0 + p_ba.y() + p_tilt.y() + p_yaw.y() + p_bg.y();
    const double v_model = f0.e_v.y() + v_ba.y() + v_tilt.y() + v_yaw.y() + v_bg.y();
    if (k >= best1) {
      const double step = 0.5 * (f.e_v.y() + frames[k - 1].e_v.y()) * (f.t - frames[k - 1].t);
      prop += step;
      jumps += f.e_p.y() - frames[k - 1].e_p.y() - step;
    }
    std::printf("## %.3f | %+.4f | %+.4f %+.4f %+.4f %+.4f %+.4f %+.4f | %+.4f %+.4f | %.1f %.1f %.1f %.1f %.1f | %+.4f %+.4f\n",
                f.t, f.e_p.y() - f0.e_p.y(), v0, p_ba.y(), p_tilt.y(), p_yaw.y(), p_bg.y(), sum, f.e_v.y(), v_model,
                nees1(f.e_p, f.P_p, 1), nees1(f.e_v, f.P_v, 1), nees1(f.e_th, f.P_th, 0), nees1(f.e_ba, f.P_ba, 1),
                nees1(f.e_th, f.P_th, 2), prop, jumps);
  }
}

/// Sets the option at dotted path `key` (of an EstimatorOptions) from `value` (bool, int or double).
struct KeySetter {
  std::string key, value, prefix;
  bool done = false;
  bool matches(const char* name) {
    if (prefix + name != key) return false;
    done = true;
    return true;
  }
  void operator()(const char* name, bool& f, const char*) {
    if (matches(name)) f = value == "true" || value == "1";
  }
  void operator()(const char* name, int& f, const char*) {
    if (matches(name)) f = std::stoi(value);
  }
  void operator()(const char* name, double& f, const char*) {
    if (matches(name)) f = std::stod(value);
  }
  template <class T>
  void operator()(const char*, T&, const char*) {}  // strings and lists: not needed here
  template <class S> void section(const char* name, S& sub) {
    const std::string saved = prefix;
    prefix += std::string(name) + ".";
    sub.visit(*this);
    prefix = saved;
  }
};

bool set_option(EstimatorOptions& o, const std::string& name) {
  if (const auto eq = name.find('='); eq != std::string::npos) {
    KeySetter k{name.substr(0, eq), name.substr(eq + 1), ""};
    o.visit(k);
    return k.done;
  }
  if (name == "reference_align") o.tracker.reference_align = true;
  else if (name == "no_fej") o.state.first_estimate_jacobians = false;
  else if (name == "no_slam") o.points.max_slam_points = 0;
  else if (name == "gate_0.99") o.points.chi2_confidence = 0.99;
  else if (name == "fixed_calibration") o.state.estimate_extrinsics = o.state.estimate_time_offset = false;
  else if (name == "max_reprojection_2.5") o.points.triangulation.max_reprojection = 2.5;
  else if (name == "no_depth_rows") o.points.depth_measurements = false;
  else if (name == "slam_drift_0.5") o.points.slam_drift_px = 0.5;
  else if (name == "planes") o.mode = "planes";
  else return false;
  return true;
}

int run_state(const sim::Simulation& simulation, const EstimatorOptions& options, const testing::OracleOptions& oracle) {
  sim::SimulatedSource source(simulation);
  Estimator est(options, source.calibration());
  testing::install_oracle(oracle, options, simulation, static_cast<std::int64_t>(simulation.seed()), est);
  std::map<Timestamp, Vec3> truth;
  for (std::size_t k = 0; k < simulation.frame_count(); ++k)
    truth[simulation.frame_stamp(k)] = simulation.camera_at_frame(k).p_CinG;
  std::vector<Vec3> e_cam, g_cam;
  bool aligned = false;
  Mat3 R_a = Mat3::Identity();  // estimate {G} = R_a · true {G} + t_a
  Vec3 t_a = Vec3::Zero();
  std::printf("# t slam_points | err_p x y z (3sigma x y) | err_v x y z (3sigma x y) | err_tilt x y (3sigma) | "
              "err_ba x y z (3sigma x y) | NEES theta p v ba | visual yaw_deg | NEES1 p_y v_y tilt_x ba_y yaw\n");
  std::vector<FrameError> frames;
  long visual_frames = 0;
  while (auto ev = source.next()) {
    for (const PoseEstimate& pose : est.process(*ev)) {
      const bool visual = est.health().frames_with_visual_update > visual_frames;
      visual_frames = est.health().frames_with_visual_update;
      e_cam.push_back(pose.p_CinG);
      g_cam.push_back(truth.at(pose.t));
      const State* st = est.state();
      if (!st) continue;
      const ImuState& x = st->imu();
      const sim::ImuStateGt gt = simulation.imu_state_at(x.t);
      if (!aligned) {
        if (ns_to_seconds(x.t) < 3.5) continue;
        const Mat3 R_d = x.R_ItoG() * gt.R_ItoG.transpose();
        R_a = Eigen::AngleAxisd(std::atan2(R_d(1, 0), R_d(0, 0)), Vec3::UnitZ()).toRotationMatrix();
        t_a = x.p_IinG - R_a * gt.p_IinG;
        aligned = true;
      }
      // Errors and covariance blocks in the scene's axes: R_s takes estimate-{G} vectors there,
      // R_i {I} vectors (orientation and bias errors live in {I}).
      const Mat3 R_s = R_a.transpose(), R_i = R_s * x.R_ItoG();
      const MatX& P = st->covariance();
      auto block = [&](int offset, const Mat3& R) { return Mat3(R * P.block<3, 3>(offset, offset) * R.transpose()); };
      const int o_pose = st->imu_pose_var().offset;
      const Mat3 P_th = block(o_pose, R_i), P_p = block(o_pose + 3, R_s);
      const Mat3 P_v = block(st->imu_vel_var().offset, R_s), P_ba = block(st->imu_ba_var().offset, R_i);
      const Vec3 e_th = -R_i * log_so3(x.R_ItoG().transpose() * R_a * gt.R_ItoG);
      const Vec3 e_p = R_s * (x.p_IinG - R_a * gt.p_IinG - t_a);
      const Vec3 e_v = R_s * (x.v_IinG - R_a * gt.v_IinG);
      const Vec3 e_ba = R_i * (x.ba - gt.ba);
      auto s3 = [](const Mat3& C, int i) { return 3.0 * std::sqrt(C(i, i)); };
      FrameError f;
      f.t = ns_to_seconds(x.t);
      f.t_ns = x.t;
      f.visual = visual;
      f.e_p = e_p;
      f.e_v = e_v;
      f.e_th = e_th;
      f.e_ba = e_ba;
      f.e_ba_I = x.ba - gt.ba;
      f.e_bg_I = x.bg - gt.bg;
      f.P_p = P_p;
      f.P_v = P_v;
      f.P_th = P_th;
      f.P_ba = P_ba;
      frames.push_back(f);
      std::printf("%.3f %zu | %+.3f %+.3f %+.3f (%.3f %.3f) | %+.4f %+.4f %+.4f (%.4f %.4f) | %+.4f %+.4f (%.4f %.4f) | "
                  "%+.4f %+.4f %+.4f (%.4f %.4f) | %.1f %.1f %.1f %.1f | %d %+.3f | %.1f %.1f %.1f %.1f %.1f\n",
                  ns_to_seconds(x.t), st->points().size(), e_p.x(), e_p.y(), e_p.z(), s3(P_p, 0),
                  s3(P_p, 1), e_v.x(), e_v.y(), e_v.z(), s3(P_v, 0), s3(P_v, 1), e_th.x(), e_th.y(), s3(P_th, 0),
                  s3(P_th, 1), e_ba.x(), e_ba.y(), e_ba.z(), s3(P_ba, 0), s3(P_ba, 1), nees(e_th, P_th), nees(e_p, P_p),
                  nees(e_v, P_v), nees(e_ba, P_ba), visual ? 1 : 0, e_th.z() * 180.0 / M_PI, nees1(e_p, P_p, 1),
                  nees1(e_v, P_v, 1), nees1(e_th, P_th, 0), nees1(e_ba, P_ba, 1), nees1(e_th, P_th, 2));
    }
  }
  decompose_blank(simulation, frames);
  const auto a = umeyama_alignment(e_cam, g_cam, false);
  if (!a) return 1;
  double s = 0.0;
  for (std::size_t i = 0; i < e_cam.size(); ++i) s += (a->apply(e_cam[i]) - g_cam[i]).squaredNorm();
  std::printf("# ATE %.4f m over %zu poses\n", std::sqrt(s / static_cast<double>(e_cam.size())), e_cam.size());
  return 0;
}

/// Per-observation lines of `tracks` between two times (OPTION dump=T0:T1), s.
struct DumpWindow {
  double from = 1e9, to = -1e9;
};

int run_tracks(const sim::Simulation& simulation, const EstimatorOptions& options, const DumpWindow& dump) {
  const sim::SceneGeometry& geometry = simulation.geometry();
  std::printf("# t observations continued | drift median px, tracks > 3 px, largest px | depth error / depth mean, rms\n");
  testing::walk_tracks(simulation, options.tracker, [&](double t, const FrameObservations& obs, const sim::CameraMotion& cam,
                                                        const std::vector<testing::TrackedObservation>& continued) {
    double dz_sum = 0.0, dz_sq = 0.0;
    int dz_n = 0;
    for (const PointObservation& ob : obs.points) {
      if (!ob.has_depth()) continue;
      const Vec3 ray = (cam.R_CtoG * Vec3(ob.uv_norm.x(), ob.uv_norm.y(), 1.0)).normalized();
      const auto hit = geometry.cast(cam.p_CinG, ray);
      if (!hit) continue;
      const double z = (cam.R_CtoG.transpose() * (hit->p - cam.p_CinG)).z(), r = (ob.depth - z) / z;
      dz_sum += r;
      dz_sq += r * r;
      ++dz_n;
    }
    std::vector<double> drift;
    for (const testing::TrackedObservation& c : continued) {
      drift.push_back(c.drift_px.norm());
      if (t < dump.from || t > dump.to) continue;
      // The drift split along the true image motion since the first sighting: negative lags
      // behind the surface point. `x` is the scene coordinate towards the plain wall (x = 10).
      const double along = c.flow_px.norm() > 1e-9 ? c.drift_px.dot(c.flow_px) / c.flow_px.norm() : 0.0;
      std::printf("## %.3f %lu px %.1f %.1f | drift %.2f along %+.2f | flow %.1f | point x %.3f y %.3f z %.3f | depth %.3f true %.3f\n",
                  t, static_cast<unsigned long>(c.ob->id), c.ob->pixel.x(), c.ob->pixel.y(), c.drift_px.norm(), along,
                  c.flow_px.norm(), c.p_first_in_scene.x(), c.p_first_in_scene.y(), c.p_first_in_scene.z(), c.ob->depth,
                  c.true_depth);
    }
    std::sort(drift.begin(), drift.end());
    const long over3 = std::count_if(drift.begin(), drift.end(), [](double d) { return d > 3.0; });
    std::printf("%.3f %zu %zu | %.2f %ld %.1f | %+.4f %.4f\n", t, obs.points.size(), drift.size(),
                drift.empty() ? 0.0 : drift[drift.size() / 2], over3, drift.empty() ? 0.0 : drift.back(),
                dz_n ? dz_sum / dz_n : 0.0, dz_n ? std::sqrt(dz_sq / dz_n) : 0.0);
  });
  return 0;
}

}  // namespace
}  // namespace pgdvio

int main(int argc, char** argv) {
  using namespace pgdvio;
  const std::string mode = argc > 1 ? argv[1] : "", wall = argc > 2 ? argv[2] : "";
  if (argc < 4 || (mode != "state" && mode != "tracks") || (wall != "plain" && wall != "noise")) {
    std::fprintf(stderr, "usage: %s state|tracks plain|noise SEED [OPTION...]\n", argv[0]);
    return 2;
  }
  sim::SimulationOverrides o;
  o.seed = std::atol(argv[3]);
  o.duration = 20.0;
  o.width = 320;
  o.height = 240;
  sim::Scene scene = testing::wall_room(wall);
  EstimatorOptions options;
  DumpWindow dump;
  testing::OracleOptions oracle;
  for (int i = 4; i < argc; ++i) {
    // The truth in place of the tracker's pixels or depths (tests/rendered_nees.hpp), `state` only.
    if (const std::string arg = argv[i]; arg.rfind("oracle_", 0) == 0 && arg.find('=') != std::string::npos) {
      const std::string key = arg.substr(7, arg.find('=') - 7), value = arg.substr(arg.find('=') + 1);
      if (key == "pixel") oracle.pixel = std::stod(value);
      else if (key == "depth") oracle.depth = std::stod(value);
      else if (key == "tracks") oracle.tracks = value;
      else if (key == "from") oracle.from = std::stod(value);
      else if (key == "to") oracle.to = std::stod(value);
      else if (key == "min_x") {
        // Only the tracks that start on a surface point this near the plain wall (x = 10 m), or on it.
        const double x = std::stod(value);
        oracle.where = [x](const Vec3& p) { return p.x() >= x; };
      }
      else {
        std::fprintf(stderr, "unknown option '%s'\n", argv[i]);
        return 2;
      }
      continue;
    }
    // The renderer's texture filtering (docs/simulator.md), for both walls alike.
    const std::string arg = argv[i], area = "area_samples=";
    if (arg.rfind(area, 0) == 0) {
      scene.sensors.camera.area_samples = std::stoi(arg.substr(area.size()));
      continue;
    }
    if (const std::string d = "dump="; arg.rfind(d, 0) == 0) {
      const std::size_t colon = arg.find(':');
      dump.from = std::stod(arg.substr(d.size(), colon - d.size()));
      dump.to = std::stod(arg.substr(colon + 1));
      continue;
    }
    if (!set_option(options, argv[i])) {
      std::fprintf(stderr, "unknown option '%s'\n", argv[i]);
      return 2;
    }
  }
  const sim::Simulation simulation(scene, o);
  return mode == "state" ? run_state(simulation, options, oracle) : run_tracks(simulation, options, dump);
}
