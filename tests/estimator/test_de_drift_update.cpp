// The de-drift update (Sec. III-F) on a ghost: the planes of a room re-enter the state seen from a
// pose that has drifted by 0.5 m and 5° of yaw, so every local plane landmark is the room's plane
// moved by that drift, and the references are the room's true planes. The update must remove most
// of the offset from the pose and from the local planes (the matched ones and the ones it was not
// told about), and the estimate must stay consistent with its covariance. The rigid pre-alignment
// is measured against a plain single EKF update on the same state.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <random>

#include "pgdvio/core/so3.hpp"
#include "pgdvio/drift/de_drift_update.hpp"
#include "pgdvio/planes/plane_measurement.hpp"
#include "pgdvio/state/state.hpp"

namespace pgdvio {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kObsSigma = 0.01;  // m, per axis of an observed Π_C

/// The room: floor and ceiling, four walls; the origin of {G} inside it (no plane through it).
std::vector<Vec3> room() {
  return {Vec3(0, 0, -1.5), Vec3(0, 0, 1.5), Vec3(-3, 0, 0), Vec3(5, 0, 0), Vec3(0, -2, 0), Vec3(0, 4, 0)};
}

struct Ghost {
  State state{StateOptions{}, SensorCalibration{}};
  Mat3 R_GtoI_true = Mat3::Identity();
  Vec3 p_IinG_true = Vec3::Zero();
  std::vector<Vec3> Pi_true;
  RigidMotion drift;
};

/// The true IMU at (1, 1, 0.2) with 30° of yaw; the estimate is the truth moved by `drift`, with a
/// prior wide enough to hold it (yaw 6°, position 0.4 m per axis). Every room plane is observed once
/// (noise kObsSigma, seeded) from the drifted clone and initializes a landmark there.
Ghost make_ghost(const RigidMotion& drift, bool fej, unsigned seed, double sigma_yaw = 6 * kDeg,
                 double sigma_p = 0.4) {
  Ghost g;
  StateOptions so;
  so.estimate_extrinsics = so.estimate_time_offset = false;
  so.first_estimate_jacobians = fej;
  g.state = State(so, SensorCalibration{});
  g.drift = drift;
  g.Pi_true = room();
  g.R_GtoI_true = exp_so3(Vec3(0.02, -0.01, 30 * kDeg)).transpose();
  g.p_IinG_true = Vec3(1.0, 1.0, 0.2);
  ImuState x;
  x.R_GtoI = g.R_GtoI_true * drift.R.transpose();  // R_ItoG = R_T R_ItoG,true
  x.p_IinG = drift.R * g.p_IinG_true + drift.t;
  g.state.set_imu(x);
  Vec15 sd;
  sd << 0.01, 0.01, sigma_yaw, Vec3::Constant(sigma_p), Vec3::Constant(0.1), Vec3::Constant(1e-3), Vec3::Constant(1e-2);
  g.state.set_imu_covariance(sd.array().square().matrix().asDiagonal());
  const Clone& c = g.state.clone(1000);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const SensorCalibration calib;
  for (std::size_t i = 0; i < g.Pi_true.size(); ++i) {
    const Vec3 z = predict_plane(g.R_GtoI_true, g.p_IinG_true, calib.R_ItoC, calib.p_IinC, g.Pi_true[i]) +
                   kObsSigma * Vec3(n01(rng), n01(rng), n01(rng));
    const Vec3 Pi0 = *plane_in_global(c.R_GtoI, c.p_IinG, calib.R_ItoC, calib.p_IinC, z);
    PlaneMeasurementJacobians J;
    const Vec3 zhat = predict_plane(c.R_GtoI_lin, c.p_IinG_lin, calib.R_ItoC, calib.p_IinC, Pi0, &J);
    const MatX H_x = J.d_pose, H_f = J.d_plane;
    const VecX r = z - zhat;
    EXPECT_TRUE(g.state.add_plane(static_cast<long>(i), Pi0, {&c.var}, H_x, H_f, r, kObsSigma * kObsSigma).accepted);
  }
  return g;
}

struct Errors {
  double pos = 0.0, rot_deg = 0.0;  ///< current IMU pose against the truth
  double matched = 0.0;             ///< largest |Π − Π_true| of the planes given as pairs, m
  double unmatched = 0.0;           ///< largest |Π − Π_true| of the other local planes, m
  double nees_pose = 0.0;           ///< pose error against its 6×6 covariance
  double lin_rot_deg = 0.0;         ///< the clone's linearization point against its estimate
};

Errors errors(const Ghost& g, const std::vector<int>& matched) {
  Errors e;
  const State& s = g.state;
  const Vec3 e_th = log_so3(s.imu().R_GtoI * g.R_GtoI_true.transpose());  // R̂ = Exp(−δθ) R: δθ ≈ −e_th
  const Vec3 e_p = g.p_IinG_true - s.imu().p_IinG;
  e.pos = e_p.norm();
  e.rot_deg = e_th.norm() / kDeg;
  Vec6 err;
  err << -e_th, e_p;
  const MatX P = s.covariance().block<6, 6>(0, 0);
  e.nees_pose = err.dot(P.ldlt().solve(err));
  for (std::size_t i = 0; i < g.Pi_true.size(); ++i) {
    const double d = (s.plane(static_cast<long>(i))->Pi_G - g.Pi_true[i]).norm();
    const bool is_matched = std::find(matched.begin(), matched.end(), static_cast<int>(i)) != matched.end();
    (is_matched ? e.matched : e.unmatched) = std::max(is_matched ? e.matched : e.unmatched, d);
  }
  const Clone& c = s.clones().begin()->second;
  e.lin_rot_deg = log_so3(c.R_GtoI_lin * c.R_GtoI.transpose()).norm() / kDeg;
  return e;
}

/// The floor and three walls are matched; the ceiling and the wall at x = −3 are not.
const std::vector<int> kMatched = {0, 3, 4, 5};

/// 5° of yaw about the true IMU position and 0.5 m: the pose is off by exactly that.
RigidMotion ghost_drift() {
  RigidMotion drift;
  drift.R = exp_so3(Vec3(0, 0, 5 * kDeg));
  drift.t = (Mat3::Identity() - drift.R) * Vec3(1.0, 1.0, 0.2) + Vec3(0.4, -0.3, 0.0);
  return drift;
}

Errors run_update(bool prealign, bool fej, unsigned seed, DeDriftResult* out = nullptr) {
  Ghost g = make_ghost(ghost_drift(), fej, seed);
  std::vector<DeDriftPair> pairs;
  for (int i : kMatched) pairs.push_back({static_cast<long>(i), g.Pi_true[i]});
  std::vector<long> local;
  for (std::size_t i = 0; i < g.Pi_true.size(); ++i) local.push_back(static_cast<long>(i));
  DeDriftOptions o;
  o.prealign = prealign;
  o.sigma = 0.02;
  o.gate_confidence = 0.999;  // the gate on (off by default): the ghost must pass it
  const DeDriftResult r = de_drift_update(g.state, pairs, local, Vec3::UnitZ(), o);
  EXPECT_TRUE(r.applied);
  EXPECT_EQ(r.pairs, 4);
  if (out) *out = r;
  const MatX& P = g.state.covariance();
  EXPECT_LT((P - P.transpose()).norm(), 1e-9);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatX>(P).eigenvalues().minCoeff(), -1e-12);
  return errors(g, kMatched);
}

TEST(DeDriftUpdate, GhostRoomOffsetIsRemovedAndTheEstimateStaysConsistent) {
  // Before: the drift itself.
  const Errors before = errors(make_ghost(ghost_drift(), true, 1), kMatched);
  std::printf("before: pose %.3f m %.2f deg, planes %.3f / %.3f m, NEES %.1f\n", before.pos, before.rot_deg,
              before.matched, before.unmatched, before.nees_pose);
  EXPECT_NEAR(before.pos, 0.5, 0.03);
  EXPECT_NEAR(before.rot_deg, 5.0, 0.3);
  // Medians over seeds of the plane observations' noise.
  std::vector<double> pos[2], rot[2], unm[2], mat[2], nees[2];
  for (unsigned seed = 1; seed <= 5; ++seed)
    for (int pre = 0; pre < 2; ++pre) {
      DeDriftResult r;
      const Errors e = run_update(pre == 1, true, seed, &r);
      std::printf("%s seed %u: pose %.4f m %.3f deg, matched %.4f m, unmatched %.4f m, NEES %.2f, chi2 %.1f, "
                  "moved %.3f m %.2f deg, clone lin point %.2f deg off\n",
                  pre ? "aligned" : "plain  ", seed, e.pos, e.rot_deg, e.matched, e.unmatched, e.nees_pose,
                  r.chi2, r.translation_m, r.rotation_deg, e.lin_rot_deg);
      pos[pre].push_back(e.pos);
      rot[pre].push_back(e.rot_deg);
      unm[pre].push_back(e.unmatched);
      mat[pre].push_back(e.matched);
      nees[pre].push_back(e.nees_pose);
    }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  for (int pre = 0; pre < 2; ++pre)
    std::printf("median %s: pose %.4f m %.3f deg, matched %.4f m, unmatched %.4f m, NEES %.2f\n",
                pre ? "aligned" : "plain", median(pos[pre]), median(rot[pre]), median(mat[pre]), median(unm[pre]),
                median(nees[pre]));
  // Most of the offset is gone from the pose and from every local plane, with the alignment; what
  // remains is of the order of the planes' noise (0.01 m per axis).
  EXPECT_LT(median(pos[1]), 0.05 * before.pos);
  EXPECT_LT(median(rot[1]), 0.1 * before.rot_deg);
  EXPECT_LT(median(mat[1]), 0.05 * before.matched);
  EXPECT_LT(median(unm[1]), 0.1 * before.unmatched);
  // Consistent: the pose error is within what its covariance allows (χ²(6): mean 6, 99.9 % 22.5).
  EXPECT_LT(median(nees[1]), 22.5);
  // The plain single update leaves the linearization's error: measured, it keeps 3x the pose error.
  EXPECT_LT(median(pos[1]), 0.5 * median(pos[0]));
  EXPECT_LT(median(nees[1]), median(nees[0]));
}

TEST(DeDriftUpdate, AnOffsetTheCovarianceRulesOutIsNotApplied) {
  // The same ghost, but the filter is sure of its pose to 0.2° and 2 cm: 0.5 m / 5° is then a false
  // match (a second identical room), and the gate leaves the state as it was.
  Ghost g = make_ghost(ghost_drift(), true, 1, 0.2 * kDeg, 0.02);
  const State before = g.state;
  std::vector<DeDriftPair> pairs;
  for (int i : kMatched) pairs.push_back({static_cast<long>(i), g.Pi_true[i]});
  DeDriftOptions gate;
  gate.gate_confidence = 0.999;  // off by default (de_drift_update.hpp says why)
  const DeDriftResult r = de_drift_update(g.state, pairs, {0, 1, 2, 3, 4, 5}, Vec3::UnitZ(), gate);
  std::printf("gated: chi2 %.0f against %.1f\n", r.innovation_chi2, r.gate);
  EXPECT_TRUE(r.gated);
  EXPECT_FALSE(r.applied);
  EXPECT_GT(r.innovation_chi2, r.gate);
  EXPECT_EQ((g.state.imu().p_IinG - before.imu().p_IinG).norm(), 0.0);
  EXPECT_EQ((g.state.covariance() - before.covariance()).norm(), 0.0);
  // With the prior that holds the ghost, the same pairs pass the gate (run_update asserts applied).
  DeDriftResult ok;
  run_update(true, true, 1, &ok);
  EXPECT_FALSE(ok.gated);
  EXPECT_LT(ok.innovation_chi2, ok.gate);
}

TEST(DeDriftUpdate, FirstEstimatesMoveWithTheAlignment) {
  // With first-estimate Jacobians the clone's linearization point is its drifted propagated pose;
  // the alignment moves it with the estimate (the first estimates stay one consistent set), so it
  // ends within the small EKF correction of the estimate, not 5° away.
  const Errors aligned = run_update(true, true, 3);
  const Errors plain = run_update(false, true, 3);
  EXPECT_LT(aligned.lin_rot_deg, 0.5);
  EXPECT_GT(plain.lin_rot_deg, 4.0);
}

// A small yaw (1°, 0.1 m) is inside the EKF's linear range: the alignment is not applied first
// (DeDriftOptions::prealign_min_yaw_deg), the EKF update alone weighs the pairs against the
// covariance, and it still removes most of the offset. The 5° ghost above is aligned first.
TEST(DeDriftUpdate, ASmallYawIsLeftToTheEkfUpdate) {
  RigidMotion drift;
  drift.R = exp_so3(Vec3(0, 0, 1 * kDeg));
  drift.t = (Mat3::Identity() - drift.R) * Vec3(1.0, 1.0, 0.2) + Vec3(0.08, -0.06, 0.0);
  for (unsigned seed = 1; seed <= 3; ++seed) {
    Ghost g = make_ghost(drift, true, seed);
    const Errors before = errors(g, kMatched);
    std::vector<DeDriftPair> pairs;
    for (int i : kMatched) pairs.push_back({static_cast<long>(i), g.Pi_true[i]});
    std::vector<long> local;
    for (std::size_t i = 0; i < g.Pi_true.size(); ++i) local.push_back(static_cast<long>(i));
    const DeDriftOptions o;
    const DeDriftResult r = de_drift_update(g.state, pairs, local, Vec3::UnitZ(), o);
    ASSERT_TRUE(r.applied);
    EXPECT_LT(log_so3(r.alignment.R).norm(), 1e-12) << "the alignment was applied";
    EXPECT_LT(r.alignment.t.norm(), 1e-12);
    const Errors after = errors(g, kMatched);
    std::printf("seed %u, 1 deg / 0.1 m: pose %.3f m %.2f deg -> %.3f m %.2f deg, NEES %.1f\n", seed, before.pos,
                before.rot_deg, after.pos, after.rot_deg, after.nees_pose);
    EXPECT_LT(after.pos, 0.5 * before.pos);
    EXPECT_LT(after.rot_deg, 0.5 * before.rot_deg);
  }
  DeDriftResult big;
  run_update(true, true, 1, &big);
  EXPECT_GT(log_so3(big.alignment.R).norm(), 4.0 * kDeg);
}

TEST(DeDriftUpdate, AlignmentRecoversARigidYawAndTranslation) {
  RigidMotion T;
  T.R = exp_so3(Vec3(0, 0, -7 * kDeg));
  T.t = Vec3(-0.2, 0.6, 0.1);
  std::vector<Vec3> from = room(), to;
  for (const Vec3& Pi : from) to.push_back(transform_plane(T.R, T.t, Pi));
  const RigidMotion A = align_planes(from, to, Vec3::UnitZ(), 10);
  EXPECT_LT(log_so3(A.R * T.R.transpose()).norm(), 1e-9);
  EXPECT_LT((A.t - T.t).norm(), 1e-9);
  // About a pivot (drift.update.align_about_pose): the same motion of {G} when the planes fit.
  const RigidMotion Ap = align_planes(from, to, Vec3::UnitZ(), 10, Vec3(2.0, -1.0, 0.5));
  EXPECT_LT(log_so3(Ap.R * T.R.transpose()).norm(), 1e-9);
  EXPECT_LT((Ap.t - T.t).norm(), 1e-9);
  // A corridor (floor and two side walls): the yaw and the translation across it are fixed, the
  // translation along it (x) is not and is left alone: of the true −0.2 m nothing is recovered,
  // what remains (4.4 mm, measured) is a later yaw step turning the translation found before it.
  // The planes still move onto their targets.
  from = {Vec3(0, 0, -1.5), Vec3(0, -1, 0), Vec3(0, 1.5, 0)};
  to.clear();
  for (const Vec3& Pi : from) to.push_back(transform_plane(T.R, T.t, Pi));
  const RigidMotion B = align_planes(from, to, Vec3::UnitZ(), 10);
  EXPECT_LT(log_so3(B.R * T.R.transpose()).norm(), 1e-9);
  EXPECT_LT(std::abs(B.t.x()), 0.01);
  for (std::size_t i = 0; i < from.size(); ++i)
    EXPECT_LT((transform_plane(B.R, B.t, from[i]) - to[i]).norm(), 1e-9);
  // Three nearly parallel walls (normals within 0.6° of ±y, as on twin-rooms): the translation
  // along them (x) and up (z) stays unconstrained, whatever the walls' small tilts say.
  from = {Vec3(0.01, 1.3, 0), Vec3(-0.03, -1.9, 0), Vec3(-0.01, -1.7, 0)};
  to = {Vec3(0.006, 1.29, 0), Vec3(-0.045, -1.86, 0), Vec3(-0.007, -1.69, 0)};
  const RigidMotion C = align_planes(from, to, Vec3::UnitZ(), 10);
  EXPECT_LT(std::abs(C.t.x()), 0.01);
  EXPECT_LT(std::abs(C.t.z()), 1e-12);
  EXPECT_LT(std::abs(C.t.y()), 0.05);
}

TEST(DeDriftUpdate, PlaneTransformJacobianMatchesNumeric) {
  const Mat3 R = exp_so3(Vec3(0.1, -0.2, 0.3));
  const Vec3 t(0.3, -0.5, 0.2), Pi(1.0, -2.0, 0.5);
  Mat3 J;
  const Vec3 y = transform_plane(R, t, Pi, &J);
  // The moved plane holds the moved points: (R n)ᵀ(R x + t) = d' for x on the plane, Π' = (R n) d'.
  const Vec3 n = Pi.normalized(), x = Pi + n.unitOrthogonal() * 0.7;
  EXPECT_NEAR((R * n).dot(R * x + t), y.dot(R * n), 1e-12);
  EXPECT_LT((y - (R * n) * y.dot(R * n)).norm(), 1e-12);
  for (int k = 0; k < 3; ++k) {
    const double h = 1e-6;
    const Vec3 e = Vec3::Unit(k) * h;
    const Vec3 num = (transform_plane(R, t, Pi + e) - transform_plane(R, t, Pi - e)) / (2 * h);
    EXPECT_LT((num - J.col(k)).norm(), 1e-7);
  }
}

}  // namespace
}  // namespace pgdvio
