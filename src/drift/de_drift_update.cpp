#include "pgdvio/drift/de_drift_update.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>

#include "pgdvio/core/assert.hpp"

namespace pgdvio {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
/// Directions of the alignment whose information is below this are not constrained by the planes
/// and are left alone. With the yaw column scaled by the planes' lever arm the 4×4 normal matrix is
/// unitless, Σ over planes of squared direction cosines: 0.05 is one plane within 77° of the
/// direction (sin² 13°). On twin-rooms three nearly parallel walls (normals within 0.5° of ±y)
/// gave the direction along them 8e-5, and solving it anyway moved the pose 0.78 m along x.
constexpr double kMinInformation = 0.05;

/// δ = −A⁺ b on the constrained eigen-directions of the 4×4 normal matrix A.
Eigen::Vector4d solve_constrained(const Eigen::Matrix4d& A, const Eigen::Vector4d& b) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(A);
  Eigen::Vector4d delta = Eigen::Vector4d::Zero();
  for (int i = 0; i < 4; ++i) {
    const double l = es.eigenvalues()(i);
    if (l < kMinInformation) continue;
    const Eigen::Vector4d v = es.eigenvectors().col(i);
    delta -= v * (v.dot(b) / l);
  }
  return delta;
}

}  // namespace

double yaw_lever_arm(const std::vector<Vec3>& Pi, const Vec3& a) {
  double lever2 = 0.0;
  for (const Vec3& P : Pi) lever2 += a.cross(P).squaredNorm();
  return std::max(std::sqrt(lever2 / static_cast<double>(std::max<std::size_t>(1, Pi.size()))), 1e-3);
}

Eigen::Matrix<double, 3, 4> yaw_translation_jacobian(const Vec3& Pi, const Vec3& n, const Vec3& a, double lever) {
  Eigen::Matrix<double, 3, 4> J;
  J.col(0) = a.cross(Pi) / lever;
  J.rightCols<3>() = n * n.transpose();
  return J;
}

namespace {

// align_planes about the origin of the given closest points.
RigidMotion align_closest_points(const std::vector<Vec3>& from, const std::vector<Vec3>& to, const Vec3& up_G,
                                 int max_iterations) {
  const Vec3 a = up_G.normalized();
  RigidMotion T;
  std::vector<Vec3> moved(from.size());
  for (int it = 0; it < max_iterations; ++it) {
    // A step δ = [δψ, δt] composes on the left, T ← (Exp(δψ a), δt) ∘ T; at δ = 0 the moved plane
    // Π_k = T(Π) changes by dΠ/dδψ = a × Π_k (it turns about a) and dΠ/dδt = n_k n_kᵀ (n' = n,
    // d' = d + nᵀδt).
    // The yaw column is scaled by the planes' rms lever arm |a × Π| (m), so ψ·lever is in metres
    // like t and the normal matrix is unitless.
    for (std::size_t i = 0; i < from.size(); ++i) moved[i] = transform_plane(T.R, T.t, from[i]);
    const double lever = yaw_lever_arm(moved, a);
    Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
    Eigen::Vector4d b = Eigen::Vector4d::Zero();
    for (std::size_t i = 0; i < from.size(); ++i) {
      const Vec3& Pi_k = moved[i];
      const Eigen::Matrix<double, 3, 4> J = yaw_translation_jacobian(Pi_k, Pi_k.normalized(), a, lever);
      const Vec3 r = Pi_k - to[i];
      A += J.transpose() * J;
      b += J.transpose() * r;
    }
    Eigen::Vector4d delta = solve_constrained(A, b);
    delta(0) /= lever;
    const Mat3 R_d = exp_so3(delta(0) * a);
    T.R = R_d * T.R;
    T.t = R_d * T.t + delta.tail<3>();
    if (delta.norm() < 1e-12) break;
  }
  return T;
}

/// The closest point Π = n d of a plane, taken about `pivot` instead of the origin.
Vec3 closest_point_about(const Vec3& Pi, const Vec3& pivot) {
  const double d = Pi.norm();
  if (!(d > 0.0)) return Pi;
  const Vec3 n = Pi / d;
  return n * (d - n.dot(pivot));
}

}  // namespace

RigidMotion align_planes(const std::vector<Vec3>& from_G, const std::vector<Vec3>& to_G, const Vec3& up_G,
                         int max_iterations, const Vec3& pivot) {
  PGDVIO_ASSERT(from_G.size() == to_G.size());
  // About the pivot: x_p = x − pivot, and the motion found there, x_p' = R x_p + t_p, is
  // x' = R x + (pivot + t_p − R pivot) in {G}.
  std::vector<Vec3> from, to;
  for (const Vec3& Pi : from_G) from.push_back(closest_point_about(Pi, pivot));
  for (const Vec3& Pi : to_G) to.push_back(closest_point_about(Pi, pivot));
  const RigidMotion Tp = align_closest_points(from, to, up_G, max_iterations);
  RigidMotion T;
  T.R = Tp.R;
  T.t = pivot + Tp.t - Tp.R * pivot;
  return T;
}

namespace {

/// The stacked pairs of Eq. (23) as they are now: r = 0 − (Π_d − Π_r), H = I on each Π_d.
struct PairRows {
  std::vector<const Variable*> vars;
  MatX H;
  VecX r;
  MatX R;
};

PairRows pair_rows(const State& state, const std::vector<DeDriftPair>& pairs, double sigma) {
  const int k = static_cast<int>(pairs.size());
  PairRows p;
  p.H = MatX::Identity(3 * k, 3 * k);
  p.r.resize(3 * k);
  for (int i = 0; i < k; ++i) {
    const PlaneLandmark* d = state.plane(pairs[i].drifting_id);
    p.vars.push_back(&d->var);
    // z_r = Π_d − Π_r + n_r with z_r = 0: the residual is what the estimate of Π_d misses.
    // dz_r/dδΠ_d = I; Π_r is a constant, so it has no column.
    p.r.segment<3>(3 * i) = pairs[i].Pi_r - d->Pi_G;
  }
  p.R = sigma * sigma * MatX::Identity(3 * k, 3 * k);
  return p;
}

double gate_multiplier(int dof, double confidence) {
  const boost::math::chi_squared dist(dof);
  return boost::math::quantile(dist, confidence) / State::chi2_quantile95(dof);
}

}  // namespace

PoseCorrection pose_correction(const Vec3& p_IinG, const Mat3& R_GtoI, const Eigen::Matrix<double, 6, 6>& P_pose,
                               const RigidMotion& T, const Vec3& a_in) {
  const Vec3 a = a_in.normalized();
  PoseCorrection pc;
  // The yaw of R about a: its rotation vector's component along a (R turns about a alone).
  pc.c(0) = a.dot(log_so3(T.R));
  pc.c.tail<3>() = T.R * p_IinG + T.t - p_IinG;
  Eigen::Matrix<double, 4, 6> J = Eigen::Matrix<double, 4, 6>::Zero();
  J.block<1, 3>(0, 0) = a.transpose() * R_GtoI.transpose();
  J.block<3, 3>(1, 3) = Mat3::Identity();
  pc.C = J * P_pose * J.transpose();
  return pc;
}

PoseCorrection pose_correction(const State& state, const RigidMotion& T, const Vec3& a) {
  const Eigen::Matrix<double, 6, 6> P = state.covariance_of({&state.imu_pose_var()});
  return pose_correction(state.imu().p_IinG, state.imu().R_GtoI, P, T, a);
}

DeDriftResult de_drift_update(State& state, const std::vector<DeDriftPair>& pairs_in,
                              const std::vector<long>& moving_planes, const Vec3& up_G,
                              const DeDriftOptions& options) {
  DeDriftResult res;
  std::vector<DeDriftPair> pairs;
  for (const DeDriftPair& p : pairs_in) {
    const PlaneLandmark* d = state.plane(p.drifting_id);
    if (d && d->var.active() && p.Pi_r.norm() > 0.0) pairs.push_back(p);
  }
  if (pairs.empty()) return res;
  if (options.gate_confidence < 1.0) {
    // The offsets as the filter sees them before anything moves: a ghost its covariance rules out
    // is a false match (e.g. a second identical room), not drift. For the gate only, a reference
    // still in the state enters with −I (its correlation with Π_d counts), a marginalized one
    // with its last covariance.
    PairRows p = pair_rows(state, pairs, options.sigma);
    const int k = static_cast<int>(pairs.size());
    for (int i = 0; i < k; ++i) {
      const PlaneLandmark* r = pairs[i].reference_id >= 0 ? state.plane(pairs[i].reference_id) : nullptr;
      if (r && r->var.active()) {
        p.vars.push_back(&r->var);
        p.H.conservativeResize(Eigen::NoChange, p.H.cols() + 3);
        p.H.rightCols<3>().setZero();
        p.H.block<3, 3>(3 * i, p.H.cols() - 3) = -Mat3::Identity();
      } else {
        p.R.block<3, 3>(3 * i, 3 * i) += pairs[i].cov_r;
      }
    }
    const UpdateResult g = state.chi2_test(p.vars, p.H, p.r, p.R,
                                           gate_multiplier(static_cast<int>(p.r.size()), options.gate_confidence));
    res.innovation_chi2 = g.chi2;
    res.gate = g.threshold;
    if (!g.accepted) {
      res.gated = true;
      return res;
    }
  }
  const Mat3 R_GtoI0 = state.imu().R_GtoI;
  const Vec3 p_IinG0 = state.imu().p_IinG;
  const bool correction_gate = options.correction_confidence < 1.0;
  RigidMotion alignment;
  if (options.prealign || correction_gate) {
    std::vector<Vec3> from, to;
    for (const DeDriftPair& p : pairs) {
      from.push_back(state.plane(p.drifting_id)->Pi_G);
      to.push_back(p.Pi_r);
    }
    // About the IMU position: the yaw turns the view about the camera (align_planes).
    alignment = align_planes(from, to, up_G, options.max_align_iterations,
                             options.align_about_pose ? state.imu().p_IinG : Vec3::Zero());
  }
  if (correction_gate) {
    // The correction the pairs ask for against how far the filter's covariance says the pose can
    // be off in the directions it drifts in (DeDriftOptions::correction_confidence).
    PGDVIO_ASSERT(options.correction_covariance_scale > 0.0);
    const PoseCorrection pc = pose_correction(state, alignment, up_G);
    res.correction_mahalanobis2 = pc.mahalanobis2(options.correction_covariance_scale);
    res.correction_gate = boost::math::quantile(boost::math::chi_squared(4), options.correction_confidence);
    if (!(res.correction_mahalanobis2 <= res.correction_gate)) {
      res.correction_gated = true;
      return res;
    }
  }
  const double yaw_deg = std::abs(up_G.normalized().dot(log_so3(alignment.R))) * kRadToDeg;
  if (options.prealign && yaw_deg >= options.prealign_min_yaw_deg) {
    res.alignment = alignment;
    // The local map moves with the pose: every plane seen with it, the drifting ones included.
    std::vector<long> moving = moving_planes;
    for (const DeDriftPair& p : pairs) moving.push_back(p.drifting_id);
    std::sort(moving.begin(), moving.end());
    moving.erase(std::unique(moving.begin(), moving.end()), moving.end());
    moving.erase(std::remove_if(moving.begin(), moving.end(), [&](long id) { return !state.plane(id); }),
                 moving.end());
    state.transform_rigid(res.alignment.R, res.alignment.t, moving);
  }
  const PairRows p = pair_rows(state, pairs, options.sigma);
  res.chi2 = state.chi2_test(p.vars, p.H, p.r, p.R).chi2;
  state.update(p.vars, p.H, p.r, p.R);
  res.applied = true;
  res.pairs = static_cast<int>(pairs.size());
  res.translation_m = (state.imu().p_IinG - p_IinG0).norm();
  res.rotation_deg = log_so3(state.imu().R_GtoI * R_GtoI0.transpose()).norm() * kRadToDeg;
  return res;
}

}  // namespace pgdvio
