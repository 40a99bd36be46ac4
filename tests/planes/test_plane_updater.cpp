// Plane landmarks in the filter on the simulator's feature-level plane measurements of the office
// scene (the planes the camera sees, exact, plus Gaussian noise here): with planes alone the IMU
// is held far better than by dead reckoning and stays consistent, every landmark is one of the
// scene's planes and none is duplicated, and small planes are marginalized once long unseen.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>
#include <set>

#include "pgdvio/core/so3.hpp"
#include "pgdvio/imu/propagator.hpp"
#include "pgdvio/planes/plane_updater.hpp"
#include "pgdvio/sim/features.hpp"
#include "pgdvio/sim/simulation.hpp"
#include "sim_truth.hpp"

namespace pgdvio {
namespace {

constexpr double kPlaneSigma = 0.01;  // m, per axis of Π_C

struct RunResult {
  double rms_pos = 0.0, nees_pos = 0.0, nees_ori = 0.0;
  int frames = 0, updates = 0, added = 0, marginalized = 0;
  State state{StateOptions{}, SensorCalibration{}};
};

/// Runs the office scene for `duration` s (every 3rd frame) with plane updates when `use_planes`;
/// planes are fed only until `planes_until` s. `area` is the area every observation reports.
/// The updater's options for this test: its measurements' covariance is exact, so no floor.
PlaneUpdaterOptions exact_noise() {
  PlaneUpdaterOptions po;
  po.sigma_floor = 0.0;
  return po;
}

RunResult run(const sim::Simulation& sim, const sim::FeatureSimulator& feats, bool use_planes,
              double area, double planes_until, const PlaneUpdaterOptions& po = exact_noise()) {
  const SensorCalibration& calib = sim.true_calibration();
  StateOptions so;
  so.estimate_extrinsics = so.estimate_time_offset = false;
  RunResult out;
  out.state = State(so, calib);
  State& state = out.state;
  const Timestamp t0 = sim.frame_capture_time(0);
  state.set_imu(testing::true_imu_state(sim, t0));
  Vec15 sd;
  sd << Vec3::Constant(1e-3), Vec3::Constant(1e-3), Vec3::Constant(1e-2), Vec3::Constant(1e-4),
      Vec3::Constant(1e-3);
  state.set_imu_covariance(sd.array().square().matrix().asDiagonal());
  Propagator prop(calib.imu, calib.gravity);
  for (const ImuSample& s : sim.imu()) prop.feed(s);
  PlaneUpdater updater(po);
  std::mt19937 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (std::size_t k = 0; k < feats.frame_count(); k += 3) {
    const sim::FeatureFrame f = feats.frame(k);
    const Timestamp t_imu = f.t_capture;
    if (k > 0) {
      const auto pr = prop.propagate(state.imu(), t_imu);
      EXPECT_TRUE(pr.has_value());
      if (!pr) break;
      state.propagate(pr->x, pr->Phi, pr->Q);
    }
    state.clone(f.t);
    if (use_planes) {
      std::vector<PlaneObservation> obs;
      if (ns_to_seconds(f.t_capture - t0) < planes_until)
        for (const sim::PlaneMeasurement& m : f.planes) {
          PlaneObservation p;
          p.Pi_C = m.n_C * m.d_C + kPlaneSigma * Vec3(n01(rng), n01(rng), n01(rng));
          p.d = p.Pi_C.norm();
          p.n = p.Pi_C / p.d;
          p.cov_Pi = kPlaneSigma * kPlaneSigma * Mat3::Identity();
          p.area = area;
          obs.push_back(p);
        }
      const PlaneUpdateStats st = updater.update(state, obs, f.t);
      out.updates += st.updated;
      out.added += st.added;
      out.marginalized += st.marginalized;
    }
    if (state.clones().size() > 11) state.marginalize_clone(*state.oldest_clone());
    const sim::ImuStateGt gt = sim.imu_state_at(t_imu);
    const Vec3 e_th = log_so3(state.imu().R_ItoG().transpose() * gt.R_ItoG);
    const Vec3 e_p = gt.p_IinG - state.imu().p_IinG;
    out.rms_pos += e_p.squaredNorm();
    out.nees_pos += e_p.dot(state.covariance().block<3, 3>(3, 3).ldlt().solve(e_p));
    out.nees_ori += e_th.dot(state.covariance().block<3, 3>(0, 0).ldlt().solve(e_th));
    ++out.frames;
  }
  out.rms_pos = std::sqrt(out.rms_pos / out.frames);
  out.nees_pos /= out.frames;
  out.nees_ori /= out.frames;
  return out;
}

class PlaneUpdaterSim : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim::SimulationOverrides ov;
    ov.duration = 20.0;
    simulation_ = new sim::Simulation(
        sim::load_scene(std::string(PGDVIO_SOURCE_DIR) + "/scenes/office.yaml"), ov);
    sim::FeatureOptions fo;
    fo.max_landmarks = 1;  // planes only
    feats_ = new sim::FeatureSimulator(*simulation_, fo);
  }
  static void TearDownTestSuite() {
    delete feats_;
    delete simulation_;
  }
  static sim::Simulation* simulation_;
  static sim::FeatureSimulator* feats_;
};
sim::Simulation* PlaneUpdaterSim::simulation_ = nullptr;
sim::FeatureSimulator* PlaneUpdaterSim::feats_ = nullptr;

TEST_F(PlaneUpdaterSim, PlanesAloneHoldTheImuAndStayConsistent) {
  const RunResult with = run(*simulation_, *feats_, true, 3.0, 1e9);
  const RunResult none = run(*simulation_, *feats_, false, 3.0, 1e9);
  std::printf("planes: pos %.4f m, NEES pos %.2f ori %.2f, %d updates, %d planes; IMU only: pos %.4f m\n",
              with.rms_pos, with.nees_pos, with.nees_ori, with.updates, with.added, none.rms_pos);
  EXPECT_GT(with.added, 4);
  EXPECT_GT(with.updates, 300);
  EXPECT_LT(with.rms_pos, 0.2 * none.rms_pos);
  EXPECT_LT(with.nees_pos, 6.0);
  EXPECT_LT(with.nees_ori, 6.0);
}

TEST_F(PlaneUpdaterSim, EveryLandmarkIsOneScenePlaneOnce) {
  const RunResult r = run(*simulation_, *feats_, true, 3.0, 1e9);
  ASSERT_GT(r.state.planes().size(), 4u);
  std::set<int> matched;
  for (const auto& [id, p] : r.state.planes()) {
    int best = -1;
    double best_err = 1e9;
    for (const sim::PlaneGt& g : simulation_->geometry().planes()) {
      const double err = (p.Pi_G - g.n * g.d).norm();
      if (err < best_err) {
        best_err = err;
        best = g.id;
      }
    }
    EXPECT_LT(best_err, 0.05) << "landmark " << id;
    EXPECT_TRUE(matched.insert(best).second) << "scene plane " << best << " held twice";
  }
}

TEST_F(PlaneUpdaterSim, SmallOrShortTrackedPlanesAreMarginalizedWhenLongUnseen) {
  PlaneUpdaterOptions po = exact_noise();
  po.marginalize_after_frames = 30;
  po.permanent_observations = 5;
  // Planes fed for the first 8 s only: small ones go 30 frames (3 s here) later, large ones seen
  // in at least 5 frames stay; with 1000 frames asked of a permanent plane, large ones go too.
  const RunResult small = run(*simulation_, *feats_, true, 0.5, 8.0, po);
  const RunResult large = run(*simulation_, *feats_, true, 3.0, 8.0, po);
  po.permanent_observations = 1000;
  const RunResult short_tracked = run(*simulation_, *feats_, true, 3.0, 8.0, po);
  EXPECT_GT(small.added, 0);
  EXPECT_EQ(small.marginalized, small.added);
  EXPECT_TRUE(small.state.planes().empty());
  EXPECT_GT(large.added, 0);
  EXPECT_EQ(large.marginalized, 0);
  EXPECT_EQ(static_cast<int>(large.state.planes().size()), large.added);
  EXPECT_EQ(short_tracked.marginalized, short_tracked.added);
}

}  // namespace
}  // namespace pgdvio
