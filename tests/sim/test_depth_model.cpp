// The depth camera model, measured from many pixels: axial σ_z(z, θ) on a fronto-parallel wall
// (Nguyen et al. 2012, with 1 mm quantization), no bias, the random dropout rate, and no depth
// beyond the grazing angle. Guards the model against changes made for rendering speed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "pgdvio/sim/depth_noise.hpp"
#include "pgdvio/sim/renderer.hpp"
#include "pgdvio/sim/simulation.hpp"
#include "test_scenes.hpp"

namespace pgdvio::sim {
namespace {

SimulationOverrides small() {
  SimulationOverrides o;
  o.width = 160;
  o.height = 120;
  o.duration = 2.0;
  return o;
}

/// Camera looking along −x of the scene (at the plain wall x = 0), yawed by `yaw` rad.
Eigen::Matrix3d looking_at_wall(double yaw) {
  Eigen::Matrix3d R_BtoG;
  R_BtoG << -1, 0, 0, 0, -1, 0, 0, 0, 1;
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_BtoG * R_CtoB();
}

struct Stats {
  double n = 0, sum = 0, sum2 = 0, expected_var = 0;
  int dropped = 0;
};

/// Depth errors over the central 40 x 40 pixels of `frames` independent frames of a wall at distance z.
Stats wall_errors(const Simulation& sim, const Renderer& r, double z, int frames) {
  const CameraModel& cam = sim.true_calibration().camera;
  const Eigen::Matrix3d R = looking_at_wall(0.0);
  const Eigen::Vector3d p = Eigen::Vector3d(z, 1.2, 1.3) - sim.origin_shift();
  Stats s;
  for (int k = 0; k < frames; ++k) {
    const RenderedFrame f = r.render(R, p, static_cast<std::size_t>(k), true);
    for (int y = 40; y < 80; ++y)
      for (int x = 60; x < 100; ++x) {
        const double zt = f.depth_true.at<float>(y, x), zm = f.depth.at<float>(y, x);
        EXPECT_NEAR(zt, z, 1e-5);  // the whole window sees the wall, square on
        if (zm == 0.0) {
          ++s.dropped;
          continue;
        }
        const Eigen::Vector2d m = cam.undistort(Eigen::Vector2d(x, y));
        const double theta = std::acos(1.0 / std::sqrt(1.0 + m.squaredNorm()));  // incidence on the wall
        const double sigma = axial_depth_sigma(zt, theta);
        s.expected_var += sigma * sigma + 1e-6 / 12.0;  // + the variance of 1 mm rounding
        s.n += 1;
        s.sum += zm - zt;
        s.sum2 += (zm - zt) * (zm - zt);
      }
  }
  s.expected_var /= s.n;
  return s;
}

TEST(DepthModel, AxialNoiseFollowsNguyenOnAFlatWall) {
  const Simulation sim(parse_scene(testing::room_yaml(), "room.yaml"), small());
  const Renderer r(sim.geometry(), sim.true_calibration().camera, sim.scene().sensors, 3);
  int dropped = 0, total = 0;
  for (double z : {0.5, 1.0, 2.0, 3.0, 4.0, 5.0}) {
    const int frames = 10;
    const Stats s = wall_errors(sim, r, z, frames);
    const double mean = s.sum / s.n, sd = std::sqrt(s.sum2 / s.n - mean * mean), want = std::sqrt(s.expected_var);
    // 16000 samples: the standard deviation is known to < 1 %, the mean to < 1 % of σ.
    std::printf("z %.1f m: sigma measured %.5f m, model %.5f m, bias %.6f m\n", z, sd, want, mean);
    EXPECT_NEAR(sd / want, 1.0, 0.04) << "z = " << z << ": measured σ " << sd << " m, model " << want << " m";
    EXPECT_LT(std::abs(mean), 0.03 * want + 1e-4) << "z = " << z << ": bias " << mean << " m";
    dropped += s.dropped;
    total += frames * 40 * 40;
  }
  // Away from edges and grazing angles, only the random dropout (0.5 %) leaves holes.
  const double rate = static_cast<double>(dropped) / total;
  EXPECT_NEAR(rate, sim.scene().sensors.depth.dropout, 0.25 * sim.scene().sensors.depth.dropout) << dropped << " of " << total;
}

TEST(DepthModel, NoDepthBeyondTheGrazingAngle) {
  const Simulation sim(parse_scene(testing::room_yaml(), "room.yaml"), small());
  const Renderer r(sim.geometry(), sim.true_calibration().camera, sim.scene().sensors, 3);
  const CameraModel& cam = sim.true_calibration().camera;
  const double graze = sim.scene().sensors.depth.grazing_deg * std::numbers::pi / 180.0;
  // Yawed 78° from square on: the wall is seen at 38°..118° across the image.
  const Eigen::Matrix3d R = looking_at_wall(78.0 * std::numbers::pi / 180.0);
  const Eigen::Vector3d p = Eigen::Vector3d(0.5, 3.0, 1.3) - sim.origin_shift();
  int beyond = 0, within = 0, valid_within = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    const RenderedFrame f = r.render(R, p, k, true);
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x) {
        const int id = f.plane_id.at<int>(y, x);
        if (id < 0 || f.depth_true.at<float>(y, x) > 5.5f) continue;
        const Eigen::Vector2d m = cam.undistort(Eigen::Vector2d(x, y));
        const Eigen::Vector3d dir = (R * Eigen::Vector3d(m.x(), m.y(), 1.0)).normalized();
        const double theta = std::acos(std::abs(sim.geometry().planes()[id].n.dot(dir)));
        const bool has_depth = f.depth.at<float>(y, x) > 0.0f;
        if (theta > graze + 0.01) {
          ++beyond;
          EXPECT_FALSE(has_depth) << x << "," << y << " at " << theta * 180.0 / std::numbers::pi << " deg";
        } else if (theta < graze - 0.1) {
          ++within;
          valid_within += has_depth;
        }
      }
  }
  std::printf("beyond the grazing angle %d, within %d (%d with depth)\n", beyond, within, valid_within);
  EXPECT_GT(beyond, 150);
  EXPECT_GT(valid_within, 0.8 * within);
}

}  // namespace
}  // namespace pgdvio::sim
