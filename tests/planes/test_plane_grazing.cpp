// Planes of a corridor seen by a wheeled camera 0.26 m above the floor (scenes/long-floor.yaml):
// the floor and the ceiling at grazing incidence. The depth-step test must not cut them into
// discontinuous blocks, and the covariance of their fits must hold what a Monte-Carlo of
// renders shows.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "pgdvio/planes/plane_extractor.hpp"
#include "pgdvio/planes/plane_updater.hpp"
#include "pgdvio/sim/renderer.hpp"
#include "pgdvio/sim/simulation.hpp"
#include "pgdvio/sim/trajectory.hpp"

namespace pgdvio {
namespace {

/// 40 m of a 2.4 m wide, 2.8 m high corridor with plain walls, as in scenes/long-floor.yaml, at
/// the 320×240 of its measured runs.
sim::Scene corridor() {
  const std::string yaml =
      "name: grazing_corridor\n"
      "seed: 1\n"
      "floor_z: 0.0\n"
      "ceiling_z: 2.8\n"
      "walls:\n"
      "  - {from: [0, 0], to: [40, 0], texture: plain}\n"
      "  - {from: [40, 2.4], to: [0, 2.4], texture: plain}\n"
      "trajectory:\n"
      "  kind: wheeled\n"
      "  waypoints: [[3, 1.2], [30, 1.2]]\n"
      "  speed: 1.0\n"
      "  camera_height: 0.26\n"
      "sensors: {camera: {width: 320, height: 240}}\n";
  return sim::parse_scene(yaml, "grazing_corridor.yaml");
}

struct Frame {
  sim::Scene scene = corridor();
  sim::SceneGeometry geo{scene, Eigen::Vector3d::Zero()};
  CameraModel cam = sim::cid_sims_calibration(scene.sensors).camera;
  Eigen::Matrix3d R_CtoG;
  Eigen::Vector3d p_CinG{3.0, 1.2, 0.26};
  /// Looking down the corridor (+x), turned by `yaw_deg` towards the left wall.
  explicit Frame(double yaw_deg = 0.0) {
    R_CtoG = Eigen::AngleAxisd(yaw_deg * std::numbers::pi / 180.0, Eigen::Vector3d::UnitZ()) * sim::R_CtoB();
  }
  /// A true plane of the scene in {C}: n·x = d, d ≥ 0.
  std::pair<Eigen::Vector3d, double> in_camera(const sim::PlaneGt& p) const {
    Eigen::Vector3d n = R_CtoG.transpose() * p.n;
    double d = p.d - p.n.dot(p_CinG);
    if (d < 0) n = -n, d = -d;
    return {n, d};
  }
};

/// The extractor with the slope test (depth_jump_slope_scale, off by default).
PlaneExtractorOptions sloped() {
  PlaneExtractorOptions o;
  o.depth_jump_slope_scale = 4.0;
  return o;
}

/// The extracted plane closest to the true plane (within 5° and 5 cm), or nullptr.
const PlaneObservation* find(const std::vector<PlaneObservation>& planes, const Eigen::Vector3d& n, double d) {
  const PlaneObservation* best = nullptr;
  for (const PlaneObservation& o : planes) {
    if (o.n.dot(n) < std::cos(5.0 * std::numbers::pi / 180.0) || std::abs(o.d - d) > 0.05) continue;
    if (!best || o.num_points > best->num_points) best = &o;
  }
  return best;
}

int count_found(const Frame& f, const std::vector<PlaneObservation>& planes, const PlaneObservation** floor) {
  int found = 0;
  for (const sim::PlaneGt& p : f.geo.planes()) {
    const auto [n, d] = f.in_camera(p);
    const PlaneObservation* o = find(planes, n, d);
    if (o && p.kind == "floor" && floor) *floor = o;
    found += o != nullptr;
  }
  return found;
}

TEST(PlaneGrazing, FloorCeilingAndWallsOfACorridorAreFound) {
  const Frame f;
  const sim::Renderer renderer(f.geo, f.cam, f.scene.sensors, 1);
  const sim::RenderedFrame r = renderer.render(f.R_CtoG, f.p_CinG, 0);
  // Without the slope test (scale 0: Feng's ratio test alone) the floor's and the ceiling's
  // steep depth gradients cut them into discontinuous blocks: 433 of the 768 blocks of this frame
  // (438 in a frame of scenes/long-floor.yaml at 103.06 s).
  PlaneExtractorOptions plain;
  plain.depth_jump_slope_scale = 0.0;
  PlaneExtractor ex_plain(f.cam, plain);
  PlaneExtractorStats st_plain;
  const auto planes_plain = ex_plain.extract(r.depth, &st_plain);
  PlaneExtractor ex(f.cam, sloped());
  PlaneExtractorStats st;
  const auto planes = ex.extract(r.depth, &st);
  const PlaneObservation* floor = nullptr;
  const int found = count_found(f, planes, &floor);
  const int found_plain = count_found(f, planes_plain, nullptr);
  std::printf("blocks discontinuous: %d of %d (slope scale 0: %d); true planes found %d (slope scale 0: %d)\n",
              st.blocks_discontinuous, st.blocks_total, st_plain.blocks_discontinuous, found, found_plain);
  EXPECT_EQ(found, 4);  // floor, ceiling, both walls
  ASSERT_NE(floor, nullptr);
  EXPECT_GT(floor->num_points, 5000);
  EXPECT_LT(st.blocks_discontinuous, st.blocks_total / 10);
  EXPECT_GT(st_plain.blocks_discontinuous, st.blocks_total / 8);
}

TEST(PlaneGrazing, RealDepthStepsStayDiscontinuous) {
  // A box 1 m in front of the far wall: its silhouette is a step of 25-50 %, far beyond the
  // slope of any surface here; the blocks across it must still be refused.
  const std::string yaml =
      "name: step\nseed: 1\nfloor_z: 0.0\nceiling_z: 2.8\n"
      "walls:\n  - {from: [6, -3], to: [6, 3], texture: plain}\n  - {from: [6, 3], to: [0, 3], texture: plain}\n"
      "  - {from: [0, 3], to: [0, -3], texture: plain}\n  - {from: [0, -3], to: [6, -3], texture: plain}\n"
      "boxes:\n  - {min: [4.0, -0.5, 0.5], max: [5.0, 0.5, 1.5], texture: plain}\n"
      "trajectory: {kind: wheeled, waypoints: [[1, 0], [2, 0]], speed: 1.0, camera_height: 1.0}\n"
      "sensors: {camera: {width: 320, height: 240}, depth: {noise: false}}\n";
  const sim::Scene scene = sim::parse_scene(yaml, "step.yaml");
  const sim::SceneGeometry geo(scene, Eigen::Vector3d::Zero());
  const CameraModel cam = sim::cid_sims_calibration(scene.sensors).camera;
  const sim::Renderer renderer(geo, cam, scene.sensors, 1);
  const Eigen::Matrix3d R_CtoG = sim::R_CtoB();
  const sim::RenderedFrame r = renderer.render(R_CtoG, Eigen::Vector3d(1.0, 0.0, 1.0), 0);
  PlaneExtractor ex(cam, sloped());
  PlaneExtractorStats st;
  ex.extract(r.depth, &st);
  // The box's front face (4 → 6 m at its left and right edges, 1 m high: about 64 × 64 px at
  // 320×240) crosses about 2 × 7 + 2 × 7 blocks of 10 px along its outline.
  std::printf("step scene: %d of %d blocks discontinuous\n", st.blocks_discontinuous, st.blocks_total);
  EXPECT_GE(st.blocks_discontinuous, 20);
}

}  // namespace
}  // namespace pgdvio

namespace pgdvio {
namespace {

/// Monte-Carlo of the fits of one true plane over `n` renders with different noise: the mean
/// error (bias) and covariance of Π = n·d in {C}, and the mean covariance the extractor reports.
struct MonteCarlo {
  int found = 0;
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sample_cov = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d reported_cov = Eigen::Matrix3d::Zero();
  double mean_rms = 0.0;
  double nees_extractor = 0.0;  ///< mean eᵀC⁻¹e of the errors under the extractor's covariance
  double nees_filter = 0.0;     ///< ... under the covariance the plane updater uses
};

MonteCarlo monte_carlo(const Frame& f, const std::string& kind, int n, const PlaneExtractorOptions& opt) {
  const sim::PlaneGt* truth = nullptr;
  for (const sim::PlaneGt& p : f.geo.planes())
    if (p.kind == kind) truth = &p;
  EXPECT_NE(truth, nullptr);
  const auto [n_true, d_true] = f.in_camera(*truth);
  const Eigen::Vector3d Pi_true = n_true * d_true;
  std::vector<Eigen::Vector3d> err;
  MonteCarlo mc;
  PlaneExtractor ex(f.cam, opt);
  const PlaneUpdater updater{PlaneUpdaterOptions{}};
  for (int k = 0; k < n; ++k) {
    const sim::Renderer renderer(f.geo, f.cam, f.scene.sensors, 100 + k);
    const auto planes = ex.extract(renderer.render(f.R_CtoG, f.p_CinG, k).depth);
    const PlaneObservation* o = find(planes, n_true, d_true);
    if (!o) continue;
    const Eigen::Vector3d e = o->Pi_C - Pi_true;
    err.push_back(e);
    mc.nees_extractor += e.dot(o->cov_Pi.ldlt().solve(e));
    mc.nees_filter += e.dot(updater.measurement_covariance(*o).ldlt().solve(e));
    mc.reported_cov += o->cov_Pi;
    mc.mean_rms += o->rms;
  }
  mc.found = static_cast<int>(err.size());
  if (mc.found < 2) return mc;
  for (const auto& e : err) mc.bias += e / mc.found;
  for (const auto& e : err) mc.sample_cov += (e - mc.bias) * (e - mc.bias).transpose() / (mc.found - 1);
  mc.reported_cov /= mc.found;
  mc.mean_rms /= mc.found;
  mc.nees_extractor /= mc.found;
  mc.nees_filter /= mc.found;
  return mc;
}

TEST(PlaneGrazing, MonteCarloOfFits) {
  const Frame f;
  for (const char* kind : {"floor", "ceiling", "wall"}) {
    const MonteCarlo mc = monte_carlo(f, kind, 30, sloped());
    EXPECT_EQ(mc.found, 30) << kind;  // in every render, not in a lucky one
    const Eigen::Vector3d s_mc = mc.sample_cov.diagonal().cwiseSqrt();
    const Eigen::Vector3d s_rep = mc.reported_cov.diagonal().cwiseSqrt();
    std::printf("%-7s found %d/30  rms %.4f m  bias [%.5f %.5f %.5f] m  sigma MC [%.5f %.5f %.5f]  reported [%.5f %.5f %.5f] m"
                "  NEES extractor %.1f, filter %.3f\n",
                kind, mc.found, mc.mean_rms, mc.bias.x(), mc.bias.y(), mc.bias.z(), s_mc.x(), s_mc.y(), s_mc.z(),
                s_rep.x(), s_rep.y(), s_rep.z(), mc.nees_extractor, mc.nees_filter);
    // The errors are mostly a bias that the Cramér-Rao bound of thousands of points leaves out
    // (measured: mean NEES 164 floor, 14 ceiling, 13 wall under the extractor's covariance);
    // the covariance the filter takes a plane with (sigma_floor added) must hold them: a mean
    // NEES at most that of a consistent 3-dof estimate.
    EXPECT_LE(mc.nees_filter, 3.0) << kind;
  }
}

}  // namespace
}  // namespace pgdvio
