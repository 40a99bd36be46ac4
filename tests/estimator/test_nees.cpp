// Filter consistency on a feature-level simulation: an MSCKF built only from the State operations
// (propagate, clone, chi² gate, update, marginalize) and the IMU propagator, with the feature
// projected out of each track's Jacobian (QR of H_f, as in Sec. III-C / OpenVINS). Over 20 seeded
// runs the average NEES of position and of orientation must lie in [1.5, 6] (3 is perfect); the
// same seed gives the same numbers.
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <map>

#include "feature_sim.hpp"
#include "pgdvio/imu/propagator.hpp"
#include "pgdvio/points/point_projection.hpp"
#include "pgdvio/points/triangulation.hpp"
#include "pgdvio/state/state.hpp"

namespace pgdvio {
namespace {

using testing::FeatureSim;

struct RunResult {
  double nees_pos = 0.0, nees_ori = 0.0;
  int samples = 0;
  double final_pos_err = 0.0;
};

class MsckfFilter {
 public:
  explicit MsckfFilter(const FeatureSim& sim) : sim_(sim), prop_(sim.noise, sim.gravity) {
    StateOptions opt;
    opt.estimate_extrinsics = opt.estimate_time_offset = opt.estimate_intrinsics = false;
    state_ = std::make_unique<State>(opt, sim.calib);
    ImuState x0 = sim.truth(0);
    x0.bg.setZero();  // the true biases are draws from the prior below
    x0.ba.setZero();
    state_->set_imu(x0);
    Vec15 sig;
    sig << Vec3::Constant(1e-3), Vec3::Constant(1e-3), Vec3::Constant(1e-2), Vec3::Constant(0.01),
        Vec3::Constant(0.1);
    state_->set_imu_covariance(sig.cwiseAbs2().asDiagonal());
    for (const ImuSample& s : sim.imu) prop_.feed(s);
  }

  void step(Timestamp t, const std::vector<FeatureSim::Obs>& obs) {
    const auto p = prop_.propagate(state_->imu(), t);
    ASSERT_TRUE(p.has_value());
    state_->propagate(p->x, p->Phi, p->Q);
    state_->clone(t);
    std::map<long, Vec2> seen;
    for (const auto& o : obs) seen[o.id] = o.pixel;
    for (const auto& [id, px] : seen) tracks_[id].emplace_back(t, px);
    msckf_update(seen);
    if (static_cast<int>(state_->clones().size()) > kMaxClones) {
      const Timestamp old = *state_->oldest_clone();
      state_->marginalize_clone(old);
      for (auto it = tracks_.begin(); it != tracks_.end();) {
        auto& v = it->second;
        while (!v.empty() && v.front().first <= old) v.erase(v.begin());
        it = v.empty() ? tracks_.erase(it) : std::next(it);
      }
    }
  }

  const State& state() const { return *state_; }

 private:
  static constexpr int kMaxClones = 6;

  /// Tracks that were lost (≥ 3 views) or span the whole window are used once and forgotten.
  void msckf_update(const std::map<long, Vec2>& seen) {
    std::vector<long> done;
    for (const auto& [id, track] : tracks_) {
      const bool lost = !seen.count(id);
      if (lost && track.size() < 3) {
        done.push_back(id);
        continue;
      }
      if (!lost && static_cast<int>(track.size()) < kMaxClones) continue;
      std::vector<TriangulationView> views;
      for (const auto& [t, px] : track) {
        const Clone& c = *state_->clone_at(t);
        const CameraPose cp = camera_pose(c.R_GtoI, c.p_IinG, state_->R_ItoC(), state_->p_IinC());
        views.push_back({cp.R_GtoC, cp.p_CinG, state_->camera().undistort(px), 0.0});
      }
      TriangulationOptions topt;
      topt.use_depth = false;
      const auto f = triangulate(views, state_->camera().fx, topt);
      done.push_back(id);
      if (!f) continue;
      const int m = 2 * static_cast<int>(track.size());
      MatX Hx = MatX::Zero(m, 6 * static_cast<int>(track.size()));
      MatX Hf(m, 3);
      VecX r(m);
      std::vector<const Variable*> vars;
      for (size_t i = 0; i < track.size(); ++i) {
        const Clone& c = *state_->clone_at(track[i].first);
        PointProjectionJacobians J;
        const auto z = project_point(c.R_GtoI, c.p_IinG, state_->R_ItoC(), state_->p_IinC(),
                                     state_->camera(), *f, &J);
        ASSERT_TRUE(z.has_value());
        r.segment<2>(2 * i) = track[i].second - *z;
        Hx.block<2, 6>(2 * i, 6 * i) = J.d_pose;
        Hf.block<2, 3>(2 * i, 0) = J.d_feature;
        vars.push_back(&c.var);
      }
      // Nullspace projection: the last m − 3 rows of Qᵀ [H_x H_f] do not involve the feature.
      const Eigen::HouseholderQR<MatX> qr(Hf);
      const MatX Qt = qr.householderQ().transpose();
      const MatX H2 = (Qt * Hx).bottomRows(m - 3);
      const VecX r2 = (Qt * r).tail(m - 3);
      const double s2 = sim_.pixel_sigma * sim_.pixel_sigma;
      if (state_->chi2_test(vars, H2, r2, s2 * MatX::Identity(m - 3, m - 3)).accepted)
        state_->update(vars, H2, r2, s2);
    }
    for (long id : done) tracks_.erase(id);
  }

  const FeatureSim& sim_;
  Propagator prop_;
  std::unique_ptr<State> state_;
  std::map<long, std::vector<std::pair<Timestamp, Vec2>>> tracks_;
};

RunResult run(unsigned seed) {
  FeatureSim sim(seed);
  std::mt19937 rng(seed * 7919u + 1u);
  MsckfFilter filter(sim);
  RunResult res;
  for (Timestamp t : sim.frame_times) {
    filter.step(t, sim.observe(t, rng));
    if (::testing::Test::HasFatalFailure()) return res;
    const ImuState& est = filter.state().imu();
    const Vec15 e = local(est, sim.truth(t));
    const MatX& P = filter.state().covariance();
    const Vec3 eo = e.segment<3>(ImuState::kTheta), ep = e.segment<3>(ImuState::kPos);
    if (t < seconds_to_ns(1.0)) continue;  // skip the first second (prior dominated)
    res.nees_ori += eo.dot(P.block<3, 3>(0, 0).ldlt().solve(eo));
    res.nees_pos += ep.dot(P.block<3, 3>(3, 3).ldlt().solve(ep));
    ++res.samples;
    res.final_pos_err = ep.norm();
  }
  res.nees_ori /= res.samples;
  res.nees_pos /= res.samples;
  return res;
}

TEST(FilterConsistency, AverageNeesOverTwentySeededRuns) {
  double pos = 0.0, ori = 0.0, err = 0.0;
  const int runs = 20;
  for (int i = 0; i < runs; ++i) {
    const RunResult r = run(100 + i);
    ASSERT_FALSE(HasFatalFailure());
    pos += r.nees_pos / runs;
    ori += r.nees_ori / runs;
    err += r.final_pos_err / runs;
  }
  std::printf("average NEES over %d runs: position %.3f, orientation %.3f; mean final position "
              "error %.3f m\n", runs, pos, ori, err);
  EXPECT_GE(pos, 1.5);
  EXPECT_LE(pos, 6.0);
  EXPECT_GE(ori, 1.5);
  EXPECT_LE(ori, 6.0);
}

TEST(FilterConsistency, SameSeedSameResult) {
  const RunResult a = run(7), b = run(7);
  EXPECT_EQ(a.nees_pos, b.nees_pos);
  EXPECT_EQ(a.nees_ori, b.nees_ori);
  EXPECT_EQ(a.final_pos_err, b.final_pos_err);
}

}  // namespace
}  // namespace pgdvio
