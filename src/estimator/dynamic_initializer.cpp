#include "pgdvio/estimator/dynamic_initializer.hpp"

#include <Eigen/Dense>
#include <cstdio>
#include <map>

#include "pgdvio/imu/propagator.hpp"

namespace pgdvio {

namespace {

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buf[200];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

Vec3 point_in_camera(const PointObservation& o) {
  return Vec3(o.uv_norm.x() * o.depth, o.uv_norm.y() * o.depth, o.depth);
}

struct Pose {
  Mat3 R;  // body to {W}
  Vec3 p;  // body origin in {W}
};

/// The camera motion from frame a to frame b by aligning their depth points: T_{C_a}{C_b}.
std::optional<RigidFit> relative_motion(const FrameObservations& fa, const FrameObservations& fb,
                                        const DynamicInitOptions& opt) {
  std::map<FeatureId, const PointObservation*> in_a;
  for (const PointObservation& o : fa.points)
    if (o.has_depth()) in_a[o.id] = &o;
  std::vector<Vec3> a, b;
  for (const PointObservation& o : fb.points) {
    auto it = in_a.find(o.id);
    if (it == in_a.end() || !o.has_depth()) continue;
    a.push_back(point_in_camera(*it->second));
    b.push_back(point_in_camera(o));
  }
  return align_points(a, b, opt.min_matches, opt.max_match_residual);
}

}  // namespace

std::optional<RigidFit> align_points(const std::vector<Vec3>& a, const std::vector<Vec3>& b,
                                     int min_matches, double max_residual) {
  const size_t n = a.size();
  if (static_cast<int>(n) < min_matches) return std::nullopt;
  std::vector<bool> in(n, true);
  RigidFit fit;
  for (int iter = 0; iter < 5; ++iter) {
    Vec3 ca = Vec3::Zero(), cb = Vec3::Zero();
    int m = 0;
    for (size_t i = 0; i < n; ++i)
      if (in[i]) {
        ca += a[i];
        cb += b[i];
        ++m;
      }
    if (m < min_matches) return std::nullopt;
    ca /= m;
    cb /= m;
    Mat3 H = Mat3::Zero();
    for (size_t i = 0; i < n; ++i)
      if (in[i]) H += (b[i] - cb) * (a[i] - ca).transpose();
    const Eigen::JacobiSVD<Mat3> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Mat3 D = Mat3::Identity();
    D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
    fit.R = svd.matrixV() * D * svd.matrixU().transpose();
    fit.t = ca - fit.R * cb;
    fit.inliers = 0;
    for (size_t i = 0; i < n; ++i) {
      in[i] = (a[i] - fit.R * b[i] - fit.t).norm() < max_residual;
      fit.inliers += in[i];
    }
  }
  if (fit.inliers < min_matches) return std::nullopt;
  return fit;
}

namespace {

/// IMU poses in {W} = the first camera frame, from the chained depth alignments.
std::optional<std::vector<Pose>> visual_imu_poses(const std::vector<const FrameObservations*>& fr,
                                                  const SensorCalibration& calib,
                                                  const DynamicInitOptions& opt, std::string* why) {
  std::vector<Pose> cams{{Mat3::Identity(), Vec3::Zero()}};
  for (size_t k = 1; k < fr.size(); ++k) {
    const auto fit = relative_motion(*fr[k - 1], *fr[k], opt);
    if (!fit) {
      *why = format("moving start: fewer than %.0f depth matches between consecutive frames",
                    opt.min_matches);
      return std::nullopt;
    }
    const Pose& prev = cams.back();
    cams.push_back({prev.R * fit->R, prev.p + prev.R * fit->t});
  }
  std::vector<Pose> imu;
  // R_ItoW = R_CtoW R_ItoC, p_IinW = p_CinW + R_CtoW p_IinC.
  for (const Pose& c : cams) imu.push_back({c.R * calib.R_ItoC, c.p + c.R * calib.p_IinC});
  return imu;
}

}  // namespace

InitAttempt try_dynamic_init(const std::deque<FrameObservations>& frames,
                             const std::deque<ImuSample>& imu, const SensorCalibration& calib,
                             const StaticInitOptions& sopt, const DynamicInitOptions& opt) {
  InitAttempt out;
  out.moving = true;
  if (static_cast<int>(frames.size()) < opt.frames) {
    out.reason = format("moving start: collecting frames for the depth-based initializer (%.0f of %.0f)",
                        frames.size(), opt.frames);
    return out;
  }
  std::vector<const FrameObservations*> fr;
  for (size_t k = frames.size() - opt.frames; k < frames.size(); ++k) fr.push_back(&frames[k]);
  const auto poses = visual_imu_poses(fr, calib, opt, &out.reason);
  if (!poses) return out;
  Propagator integ(calib.imu, 0.0);  // gravity-free: integrates ∫R a and ∫∫R a in {W}
  for (const ImuSample& s : imu) integ.feed(s);
  const int n = static_cast<int>(fr.size());
  std::vector<Timestamp> t(n);
  for (int k = 0; k < n; ++k) t[k] = fr[k]->t + calib.time_offset;
  // Gyroscope bias: gyro-integrated minus visual rotation over each interval.
  Vec3 bias_sum = Vec3::Zero();
  double dt_sum = 0.0;
  std::vector<Vec3> bias_k;  // each interval's own estimate, rad/s
  std::vector<double> dt_k;
  for (int k = 1; k < n; ++k) {
    ImuState x;
    x.t = t[k - 1];
    const auto r = integ.predict(x, t[k]);
    if (!r) {
      out.reason = "moving start: IMU readings do not cover the initialization window yet";
      return out;
    }
    const Mat3 dR_vis = (*poses)[k - 1].R.transpose() * (*poses)[k].R;
    const Vec3 d = log_so3(r->R_ItoG()) - log_so3(dR_vis);
    const double dt = ns_to_seconds(t[k] - t[k - 1]);
    bias_sum += d;
    dt_sum += dt;
    bias_k.push_back(d / dt);
    dt_k.push_back(dt);
  }
  const Vec3 bg_mean = bias_sum / dt_sum;
  // The mean's standard error per axis, from the intervals' scatter about it (time-weighted).
  Vec3 scatter = Vec3::Zero();
  for (size_t k = 0; k < bias_k.size(); ++k) scatter += dt_k[k] * (bias_k[k] - bg_mean).cwiseAbs2();
  const Vec3 se2 = scatter / dt_sum / std::max(1.0, static_cast<double>(bias_k.size()) - 1.0);
  // Fused with the zero-mean prior N(0, sigma_gyro_bias²): on exact images se ≪ the prior and the
  // mean stands; on a fast hand-held start (TUM fr1/rpy: se ≈ 0.024 rad/s against a true bias of
  // ~0.002) it is pulled toward zero. See DynamicInitOptions::sigma_gyro_bias for the covariance.
  const double sp2 = opt.sigma_gyro_bias * opt.sigma_gyro_bias;
  Vec3 bg;
  for (int a = 0; a < 3; ++a) bg[a] = bg_mean[a] * sp2 / (sp2 + se2[a]);
  // Linear system in [v_0, g] (header comment), one 3-row block per interval.
  Eigen::MatrixXd A(3 * (n - 1), 6);
  Eigen::VectorXd b(3 * (n - 1));
  std::vector<Vec3> dv(n, Vec3::Zero());  // ∫R a from t_0 to t_k
  for (int k = 1; k < n; ++k) {
    ImuState x;
    x.t = t[k - 1];
    x.R_GtoI = (*poses)[k - 1].R.transpose();
    x.bg = bg;
    const ImuState r = *integ.predict(x, t[k]);
    const double dt = ns_to_seconds(t[k] - t[k - 1]), tk1 = ns_to_seconds(t[k - 1] - t[0]);
    A.block<3, 3>(3 * (k - 1), 0) = dt * Mat3::Identity();
    A.block<3, 3>(3 * (k - 1), 3) = (tk1 * dt + 0.5 * dt * dt) * Mat3::Identity();
    b.segment<3>(3 * (k - 1)) = (*poses)[k].p - (*poses)[k - 1].p - r.p_IinG - dv[k - 1] * dt;
    dv[k] = dv[k - 1] + r.v_IinG;
  }
  const Eigen::VectorXd sol = A.colPivHouseholderQr().solve(b);
  Vec3 g = sol.tail<3>();
  if (std::abs(g.norm() - calib.gravity) > opt.max_gravity_error) {
    out.reason = format("moving start: gravity estimate %.2f m/s^2 is not %.2f (poor depth or motion)",
                        g.norm(), calib.gravity);
    return out;
  }
  // Fix the magnitude, re-solve the velocity.
  g = calib.gravity * g.normalized();
  const Eigen::VectorXd b2 = b - A.rightCols<3>() * g;
  const Vec3 v0 = A.leftCols<3>().colPivHouseholderQr().solve(b2);
  const Vec3 v_last = v0 + g * ns_to_seconds(t[n - 1] - t[0]) + dv[n - 1];
  // {W} -> {G}: gravity along −z.
  const Mat3 R_WtoG = Eigen::Quaterniond::FromTwoVectors(g.normalized(), Vec3(0, 0, -1)).toRotationMatrix();
  ImuInit init;
  init.x.t = t[n - 1];
  init.x.R_GtoI = (R_WtoG * poses->back().R).transpose();
  init.x.p_IinG = R_WtoG * (poses->back().p - poses->front().p);
  init.x.v_IinG = R_WtoG * v_last;
  init.x.bg = bg;
  init.bg_standard_error = se2.cwiseSqrt();
  Vec15 sig;
  sig << opt.sigma_tilt, opt.sigma_tilt, sopt.sigma_yaw, Vec3::Constant(sopt.sigma_position),
      Vec3::Constant(opt.sigma_velocity), Vec3::Constant(opt.sigma_gyro_bias),
      Vec3::Constant(sopt.sigma_accel_bias);
  Mat15 P = sig.cwiseAbs2().asDiagonal();
  const Mat3 R = init.x.R_GtoI;  // tilt/yaw split in {G}, the error lives in {I}
  P.block<3, 3>(0, 0) = R * P.block<3, 3>(0, 0) * R.transpose();
  init.P = P;
  out.init = init;
  out.reason.clear();
  return out;
}

}  // namespace pgdvio
