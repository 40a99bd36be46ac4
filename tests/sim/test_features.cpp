#include <gtest/gtest.h>

#include "pgdvio/sim/features.hpp"
#include "test_scenes.hpp"

namespace pgdvio::sim {
namespace {

TEST(Features, MeasurementsAgreeWithGroundTruth) {
  const Simulation sim(parse_scene(testing::room_yaml(), "room.yaml"));
  FeatureOptions o;
  o.pixel_sigma = 0.0;
  o.depth_noise = false;
  const FeatureSimulator fs(sim, o);
  ASSERT_GT(fs.landmarks().size(), 200u);
  ASSERT_GT(fs.frame_count(), 300u);
  const CameraModel& cam = sim.true_calibration().camera;
  for (std::size_t k : {0ul, 150ul, 300ul}) {
    const FeatureFrame f = fs.frame(k);
    EXPECT_GT(f.points.size(), 20u) << k;
    EXPECT_FALSE(f.planes.empty());
    for (const PointMeasurement& m : f.points) {
      const Landmark& l = fs.landmarks()[m.id];
      const Eigen::Vector3d p_C = f.camera.R_CtoG.transpose() * (l.p_FinG - f.camera.p_CinG);
      EXPECT_LT((p_C - m.p_FinC).norm(), 1e-9);
      EXPECT_LT((*cam.project(p_C) - m.pixel).norm(), 1e-9);
      if (m.depth > 0) {
        EXPECT_NEAR(m.depth, p_C.z(), 1e-12);
      }
      // A landmark on a reported plane satisfies the plane's equation in {C}.
      for (const PlaneMeasurement& pl : f.planes)
        if (pl.id == l.plane_id) {
          EXPECT_NEAR(pl.n_C.dot(m.p_FinC), pl.d_C, 1e-9);
        }
    }
    for (const PlaneMeasurement& pl : f.planes) {
      EXPECT_NEAR(pl.n_C.norm(), 1.0, 1e-12);
      EXPECT_GE(pl.d_C, 0.0);
    }
  }
}

TEST(Features, DeterministicPerFrame) {
  const Simulation sim(parse_scene(testing::room_yaml(), "room.yaml"));
  const FeatureSimulator a(sim), b(sim);
  const FeatureFrame fa = a.frame(200), fb = b.frame(200);
  ASSERT_EQ(fa.points.size(), fb.points.size());
  for (std::size_t i = 0; i < fa.points.size(); ++i) {
    EXPECT_EQ(fa.points[i].pixel, fb.points[i].pixel);
    EXPECT_EQ(fa.points[i].depth, fb.points[i].depth);
  }
}

TEST(Features, NoisyDepthFollowsTheModel) {
  const Simulation sim(parse_scene(testing::room_yaml(), "room.yaml"));
  const FeatureSimulator fs(sim);
  int valid = 0, total = 0;
  double worst = 0.0;
  for (std::size_t k = 0; k < fs.frame_count(); k += 30) {
    const FeatureFrame f = fs.frame(k);
    for (const PointMeasurement& m : f.points) {
      if (m.depth_true < 0.3 || m.depth_true > 6.0) {
        EXPECT_EQ(m.depth, 0.0);
        continue;
      }
      const Eigen::Vector3d n_C = f.camera.R_CtoG.transpose() * fs.landmarks()[m.id].n_G;
      const double cos_incidence = std::abs(n_C.dot(m.p_FinC.normalized()));
      if (cos_incidence < std::cos(80.0 * M_PI / 180.0)) {
        EXPECT_EQ(m.depth, 0.0);  // grazing ray
        continue;
      }
      ++total;
      if (m.depth <= 0) continue;
      ++valid;
      worst = std::max(worst, std::abs(m.depth - m.depth_true) / (0.0012 + 0.0019 * std::pow(m.depth_true - 0.4, 2) + 0.01));
    }
  }
  EXPECT_GT(valid, 0.98 * total);  // in range and not grazing: only dropout loses depth
  EXPECT_LT(worst, 6.0);
}

}  // namespace
}  // namespace pgdvio::sim
