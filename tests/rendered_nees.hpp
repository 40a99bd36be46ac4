#pragma once
// The Monte-Carlo NEES of the whole image pipeline on rendered images, shared by
// bench/nees_rendered.cpp and tests/estimator/test_nees_rendered.cpp. The simulator renders
// colour and depth in memory and the Estimator runs on them as `pgdvio run` does.
//
// Alignment: a VIO cannot observe its global yaw and position, and the estimator starts with
// them fixed (a σ of 1e-4). Each run's truth is therefore aligned to the first estimate by the
// yaw and the translation that make the first state's yaw and position equal; the errors after
// that are errors of the motion since the start, which the filter's covariance does describe.
// Roll, pitch, velocity and biases are not aligned. NEES per frame is eᵀ P⁻¹ e of the 3×3 blocks
// of position and orientation (IMU frame, the filter's error convention).
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <random>
#include <string>
#include <utility>

#include <Eigen/Cholesky>

#include "pgdvio/estimator/estimator.hpp"
#include "pgdvio/points/triangulation.hpp"
#include "pgdvio/sim/simulation.hpp"
#include "pgdvio/sim/source.hpp"
#include "pgdvio/state/state.hpp"
#include "sim_truth.hpp"

namespace pgdvio::testing {

/// Diagnosis: the truth in place of the tracker's measurements.
struct OracleOptions {
  /// < 0 off; else each track's pixel is the true projection of the point under its first
  /// pixel plus white noise of this σ, px.
  double pixel = -1.0;
  /// < 0 off; else each depth is that point's true depth plus white noise of this fraction of
  /// the depth model's σ.
  double depth = -1.0;
  /// Which tracks: "all", "slam" (SLAM points in the state) or "msckf" (the others).
  std::string tracks = "all";
  /// Only the observations of frames stamped within [from, to] (s) are replaced; a track's point
  /// is still the one under its first pixel, also when that came before `from`.
  double from = -INFINITY, to = INFINITY;
  /// When set, only the tracks (or anchors) whose first surface point, in the scene's frame
  /// (the simulator's world frame plus its origin_shift), it accepts.
  std::function<bool(const Vec3&)> where;
};

struct RenderedNeesResult {
  double nees_pos = 0.0, nees_ori = 0.0;  ///< sums over the samples
  double nees_vel = 0.0, nees_bg = 0.0, nees_ba = 0.0;  ///< the same for the other IMU blocks
  int samples = 0;
  double final_pos_err = 0.0, final_pos_sigma = 0.0;  ///< m
  double final_yaw_err = 0.0, final_yaw_sigma = 0.0;  ///< deg
};

inline Mat3 rot_z(double a) {
  Mat3 R;
  R << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return R;
}

/// Aligns the truth to the first estimate by yaw and translation (header comment).
struct TruthAlignment {
  Mat3 R = Mat3::Identity();
  Vec3 p_true0 = Vec3::Zero(), p_est0 = Vec3::Zero();
  ImuState apply(const ImuState& truth) const {
    ImuState x = truth;
    x.R_GtoI = truth.R_GtoI * R.transpose();
    x.p_IinG = R * (truth.p_IinG - p_true0) + p_est0;
    x.v_IinG = R * truth.v_IinG;
    return x;
  }
};

/// Puts the truth with white noise in place of the tracker's pixels or depths (OracleOptions),
/// to tell the front end's errors from the filter's own inconsistency. The point a track
/// follows is the surface point under its first pixel (true pose and camera).
inline void install_oracle(const OracleOptions& a, const EstimatorOptions& opts, const sim::Simulation& simulation,
                           std::int64_t seed, Estimator& est) {
  if (a.pixel < 0.0 && a.depth < 0.0) return;
  auto frame_of = std::make_shared<std::map<Timestamp, std::size_t>>();
  for (std::size_t k = 0; k < simulation.frame_count(); ++k) (*frame_of)[simulation.frame_stamp(k)] = k;
  auto point = std::make_shared<std::map<FeatureId, Vec3>>();
  // With the tracker's anchors (TrackerOptions::reference_anchor) the SLAM point is the anchor's:
  // the surface point under the first pixel of each anchor (track id, epoch).
  auto anchor_point = std::make_shared<std::map<std::pair<FeatureId, std::uint32_t>, Vec3>>();
  auto rng = std::make_shared<std::mt19937_64>(static_cast<std::uint64_t>(seed) * 7919u + 17u);
  est.set_observation_hook([a, &opts, &simulation, &est, frame_of, point, anchor_point, rng](FrameObservations& obs) {
    const auto k = frame_of->find(obs.t);
    if (k == frame_of->end()) return;
    const sim::CameraMotion c = simulation.camera_at_frame(k->second);
    const CameraModel& cam = simulation.true_calibration().camera;
    std::normal_distribution<double> n01(0.0, 1.0);
    for (PointObservation& o : obs.points) {
      if (a.tracks != "all") {
        const bool slam = est.state() && est.state()->point(static_cast<long>(o.id));
        if (slam != (a.tracks == "slam")) continue;
      }
      auto f = point->find(o.id);
      if (f == point->end()) {
        const auto hit = simulation.geometry().cast(c.p_CinG, c.R_CtoG * Vec3(o.uv_norm.x(), o.uv_norm.y(), 1.0));
        if (!hit) continue;
        f = point->emplace(o.id, hit->p).first;
      }
      std::map<std::pair<FeatureId, std::uint32_t>, Vec3>::iterator fa = anchor_point->end();
      if (o.anchor && o.anchor->valid) {
        const std::pair<FeatureId, std::uint32_t> key{o.id, o.anchor->epoch};
        fa = anchor_point->find(key);
        if (fa == anchor_point->end()) {
          const Vec2& uv = o.anchor->uv_norm;
          if (const auto hit = simulation.geometry().cast(c.p_CinG, c.R_CtoG * Vec3(uv.x(), uv.y(), 1.0)))
            fa = anchor_point->emplace(key, hit->p).first;
        }
      }
      if (ns_to_seconds(obs.t) < a.from || ns_to_seconds(obs.t) > a.to) continue;
      // Replaces one measurement (pixel, normalized coordinates, depth) by the truth of p_G.
      const auto replace = [&](const Vec3& p_G, Vec2& pixel, Vec2& uv_norm, double& depth) {
        const Vec3 p_C = c.R_CtoG.transpose() * (p_G - c.p_CinG);
        const auto q = cam.project(p_C);
        if (!q) return;
        if (a.pixel >= 0.0) {
          pixel = *q + a.pixel * Vec2(n01(*rng), n01(*rng));
          uv_norm = cam.undistort(pixel);
        }
        if (a.depth >= 0.0 && depth > 0.0)
          depth = p_C.z() + a.depth * depth_sigma(p_C.z(), opts.points.triangulation) * n01(*rng);
      };
      const auto where = [&](const Vec3& p_G) { return !a.where || a.where(p_G + simulation.origin_shift()); };
      if (where(f->second)) replace(f->second, o.pixel, o.uv_norm, o.depth);
      if (fa != anchor_point->end() && where(fa->second))
        replace(fa->second, o.anchor->pixel, o.anchor->uv_norm, o.anchor->depth);
    }
  });
}

/// NEES of one run of the Estimator on `simulation`'s rendered images, from `skip` s after
/// initialization on (truth aligned by yaw and position to the first estimate); `csv`
/// (optional) gets one line per frame.
inline RenderedNeesResult rendered_nees(const sim::Simulation& simulation, const EstimatorOptions& opts,
                                        const OracleOptions& oracle, double skip, std::ostream* csv = nullptr) {
  sim::SimulatedSource source(simulation);
  Estimator est(opts, source.calibration());
  install_oracle(oracle, opts, simulation, static_cast<std::int64_t>(simulation.seed()), est);
  if (csv) *csv << "t,nees_pos,nees_ori,ex,ey,ez,sx,sy,sz,eox,eoy,eoz,sox,soy,soz\n";
  RenderedNeesResult r;
  std::optional<TruthAlignment> align;
  Timestamp t_init = 0;
  while (auto e = source.next()) {
    if (est.process(*e).empty() || !est.state()) continue;
    const State& st = *est.state();
    const ImuState& x = st.imu();
    const ImuState truth = true_imu_state(simulation, x.t);
    if (!align) {
      const Mat3 M = x.R_ItoG() * truth.R_ItoG().transpose();  // true → estimated, in {G}
      align = TruthAlignment{rot_z(std::atan2(M(1, 0), M(0, 0))), truth.p_IinG, x.p_IinG};
      t_init = x.t;
    }
    const Vec15 err = local(x, align->apply(truth));
    const int off = st.imu_pose_var().offset;
    const Mat3 P_ori = st.covariance().block<3, 3>(off, off);
    const Mat3 P_pos = st.covariance().block<3, 3>(off + 3, off + 3);
    const Vec3 eo = err.segment<3>(ImuState::kTheta), ep = err.segment<3>(ImuState::kPos);
    const double n_pos = ep.dot(P_pos.ldlt().solve(ep)), n_ori = eo.dot(P_ori.ldlt().solve(eo));
    if (csv)
      *csv << ns_to_seconds(x.t) << ',' << n_pos << ',' << n_ori << ',' << ep.x() << ',' << ep.y()
          << ',' << ep.z() << ',' << std::sqrt(P_pos(0, 0)) << ',' << std::sqrt(P_pos(1, 1)) << ','
          << std::sqrt(P_pos(2, 2)) << ',' << eo.x() << ',' << eo.y() << ',' << eo.z() << ','
          << std::sqrt(P_ori(0, 0)) << ',' << std::sqrt(P_ori(1, 1)) << ','
          << std::sqrt(P_ori(2, 2)) << '\n';
    r.final_pos_err = ep.norm();
    r.final_pos_sigma = std::sqrt(P_pos.trace());
    // Yaw in {G}: the error's rotation about gravity (R_ItoG δθ for the body-frame error).
    r.final_yaw_err = std::abs((x.R_ItoG() * eo).z()) * 180.0 / M_PI;
    const Mat3 P_g = x.R_ItoG() * P_ori * x.R_GtoI;
    r.final_yaw_sigma = std::sqrt(P_g(2, 2)) * 180.0 / M_PI;
    if (ns_to_seconds(x.t - t_init) < skip) continue;
    r.nees_pos += n_pos;
    r.nees_ori += n_ori;
    const auto block_nees = [&](int b, const Variable& var) {
      const Vec3 e = err.segment<3>(b);
      return e.dot(st.covariance().block<3, 3>(var.offset, var.offset).ldlt().solve(e));
    };
    r.nees_vel += block_nees(ImuState::kVel, st.imu_vel_var());
    r.nees_bg += block_nees(ImuState::kBg, st.imu_bg_var());
    r.nees_ba += block_nees(ImuState::kBa, st.imu_ba_var());
    ++r.samples;
  }
  return r;
}

}  // namespace pgdvio::testing
