// The rendered texture moves with the surface: features of a wall's texture,
// rendered at two nearby poses, move on the image by the displacement the
// geometry projects.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>
#include <random>
#include <vector>

#include "pgdvio/sim/renderer.hpp"
#include "pgdvio/sim/simulation.hpp"
#include "pgdvio/sim/trajectory.hpp"
#include "test_scenes.hpp"

namespace pgdvio::sim {
namespace {

using Vec3 = Eigen::Vector3d;

Eigen::Matrix3d yaw_R(double yaw) { return Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix() * R_CtoB(); }

struct Motion {
  double n = 0, mx = 0, my = 0, rms = 0, med_x = 0, near_n = 0, near_mx = 0;
};

/// KLT from A to B on features of image A (Shi-Tomasi corners, or brick
/// corners), against the projection of the surface point under each feature.
Motion measure(const Simulation& sim, const Renderer& r, const Eigen::Matrix3d& RA, const Vec3& pA,
               const Eigen::Matrix3d& RB, const Vec3& pB, Texture want, bool brick_corners) {
  const CameraModel& cam = sim.true_calibration().camera;
  const RenderedFrame a = r.render(RA, pA, 0), b = r.render(RB, pB, 0);
  cv::Mat ga, gb;
  cv::cvtColor(a.color, ga, cv::COLOR_BGR2GRAY);
  cv::cvtColor(b.color, gb, cv::COLOR_BGR2GRAY);
  std::vector<cv::Point2f> p0, p1, truth;
  std::vector<double> depth;
  auto add = [&](const Vec3& X) {
    const auto qa = cam.project(RA.transpose() * (X - pA)), qb = cam.project(RB.transpose() * (X - pB));
    if (!qa || !qb) return;
    const double m = 12;
    if (qa->x() < m || qa->y() < m || qa->x() > cam.width - m || qa->y() > cam.height - m) return;
    if (qb->x() < m || qb->y() < m || qb->x() > cam.width - m || qb->y() > cam.height - m) return;
    // Visible and on the wanted texture in both views.
    for (const auto& [R, p] : {std::pair{RA, pA}, std::pair{RB, pB}}) {
      const auto h = sim.geometry().cast(p, X - p);
      if (!h || h->texture != want || (h->p - X).norm() > 1e-6) return;
    }
    p0.emplace_back(static_cast<float>(qa->x()), static_cast<float>(qa->y()));
    depth.push_back((RA.transpose() * (X - pA)).z());
    truth.emplace_back(static_cast<float>(qb->x()), static_cast<float>(qb->y()));
  };
  if (brick_corners) {
    // The brick texture's cells (src/sim/textures.hpp Brick): rows 0.075 m,
    // bricks 0.22 m, odd rows shifted by half a brick, 12 mm mortar on the low
    // sides; the corner of a brick's face.
    for (const Rect& rc : sim.geometry().rects()) {
      if (rc.texture != want) continue;
      for (int row = 0; row * 0.075 < rc.lv; ++row)
        for (int col = -1; col * 0.22 < rc.lu; ++col) {
          const double u = col * 0.22 - (row & 1) * 0.11 + 0.012, v = row * 0.075 + 0.012;
          if (u < 0 || u > rc.lu || v > rc.lv) continue;
          add(rc.o + rc.eu * u + rc.ev * v);
        }
    }
  } else {
    std::vector<cv::Point2f> kp;
    cv::goodFeaturesToTrack(ga, kp, 400, 0.01, 6.0);
    for (const cv::Point2f& k : kp) {
      const Eigen::Vector2d nrm = cam.undistort(Eigen::Vector2d(k.x, k.y));
      const auto h = sim.geometry().cast(pA, RA * Vec3(nrm.x(), nrm.y(), 1.0));
      if (h) add(h->p);
    }
  }
  Motion out;
  if (p0.empty()) return out;
  std::vector<uchar> st;
  std::vector<float> err;
  p1 = p0;
  // Image A resampled into B's view through the true geometry (each B pixel's
  // ray cast onto the scene, projected into A): B's window then differs from
  // it only if the texture does not move with the surface. KLT from the true
  // B pixel, without a pyramid.
  cv::Mat mx(gb.size(), CV_32FC1, cv::Scalar(-1)), my(gb.size(), CV_32FC1, cv::Scalar(-1));
  for (int y = 0; y < gb.rows; ++y)
    for (int x = 0; x < gb.cols; ++x) {
      const Eigen::Vector2d nrm = cam.undistort(Eigen::Vector2d(x, y));
      const auto h = sim.geometry().cast(pB, RB * Vec3(nrm.x(), nrm.y(), 1.0));
      if (!h) continue;
      if (const auto q = cam.project(RA.transpose() * (h->p - pA))) {
        mx.at<float>(y, x) = static_cast<float>(q->x());
        my.at<float>(y, x) = static_cast<float>(q->y());
      }
    }
  cv::Mat wa;
  cv::remap(ga, wa, mx, my, cv::INTER_CUBIC, cv::BORDER_REPLICATE);
  p0 = truth;
  p1 = truth;
  cv::calcOpticalFlowPyrLK(wa, gb, p0, p1, st, err, cv::Size(15, 15), 0,
                           cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-4),
                           cv::OPTFLOW_USE_INITIAL_FLOW);

  std::vector<double> exs;
  for (std::size_t i = 0; i < p0.size(); ++i) {
    if (!st[i]) continue;
    const double ex = p1[i].x - truth[i].x, ey = p1[i].y - truth[i].y;
    if (std::hypot(ex, ey) > 2.0) continue;  // lost
    exs.push_back(ex);
    if (depth[i] < 2.0) out.near_n += 1, out.near_mx += ex;
    out.n += 1;
    out.mx += ex;
    out.my += ey;
    out.rms += ex * ex + ey * ey;
  }
  std::nth_element(exs.begin(), exs.begin() + exs.size() / 2, exs.end());
  out.med_x = exs[exs.size() / 2];
  if (out.near_n > 0) out.near_mx /= out.near_n;
  out.mx /= out.n;
  out.my /= out.n;
  out.rms = std::sqrt(out.rms / out.n);
  return out;
}

// KLT between two renders 2 cm apart along the view (or 1 cm sideways), the
// first warped through the true geometry into the second's view, 64 samples a
// pixel (close to the pixel's box filter): if the texture moves with its
// surface, the windows agree up to the renders' own sampling, and KLT stays at
// the true pixel on brick as on poster and wood.
TEST(TextureMotion, FeaturesMoveAsTheGeometryProjects) {
  Scene s = parse_scene(testing::room_yaml("wheeled", "sensors: {depth: {noise: false}, color: {pixel_noise: 0}}\n"),
                        "room.yaml");
  s.sensors.camera.area_samples = 64;
  SimulationOverrides o;
  o.width = 320;
  o.height = 240;
  o.duration = 2.0;
  const Simulation sim(s, o);
  const Renderer r(sim.geometry(), sim.true_calibration().camera, sim.scene().sensors, 1);
  const Vec3 sh = sim.origin_shift();
  struct Wall {
    Texture t;
    double yaw;  // looking at the wall
    Vec3 at;     // a point on it (scene frame)
  };
  for (const Wall& w : {Wall{Texture::kBrick, -std::numbers::pi / 2, Vec3(5.0, 0.0, 1.2)},
                        Wall{Texture::kPoster, 0.0, Vec3(10.0, 3.0, 1.2)},
                        Wall{Texture::kWood, std::numbers::pi / 2, Vec3(3.0, 6.0, 1.2)}})
    for (double slant_deg : {0.0, 45.0})
      for (double dist : {1.2, 2.0})
        for (int kind = 0; kind < 2; ++kind) {
          const Vec3 nrm(std::cos(w.yaw), std::sin(w.yaw),
                         0.0);  // into the wall
          const Eigen::Matrix3d R = yaw_R(w.yaw + slant_deg * std::numbers::pi / 180.0);
          const Vec3 look = R.col(2);
          const Vec3 pA = w.at - sh - look * (dist / std::abs(look.dot(nrm)));
          const Vec3 pB = kind == 0 ? Vec3(pA + 0.02 * look) : Vec3(pA + 0.01 * R.col(0));
          for (bool corners : {false, true}) {
            if (corners && w.t != Texture::kBrick) continue;
            const Motion m = measure(sim, r, R, pA, R, pB, w.t, corners);
            std::printf(
                "%-6s %s slant %2.0f dist %.1f %-8s: %4.0f features, "
                "KLT - true mean (%7.4f, %7.4f) RMS %.4f px, "
                "median x %7.4f, %4.0f nearer than 2 m: mean x %7.4f\n",
                texture_name(w.t), corners ? "corners" : "ShiTom ", slant_deg, dist,
                kind == 0 ? "approach" : "sideways", m.n, m.mx, m.my, m.rms, m.med_x, m.near_n, m.near_mx);
            ASSERT_GT(m.n, 100);
            // Frontal: every feature. At 45 degrees the points nearer than 2 m:
            // the far side of a slanted wall is sampled coarser than a 2 cm
            // approach resolves.
            if (slant_deg == 0.0) {
              EXPECT_LT(std::abs(m.mx), 0.04);
            } else if (m.near_n >= 50) {
              EXPECT_LT(std::abs(m.near_mx), 0.045);
            }
          }
        }
}

}  // namespace
}  // namespace pgdvio::sim

namespace pgdvio::sim {
namespace {

/// Mortar or brick face at surface coordinates (u, v), m, from the brick
/// texture's layout (src/sim/textures.hpp Brick), in double precision; `margin`
/// = distance to the nearest joint edge.
bool brick_mortar(double u, double v, double& margin) {
  const double row_h = 0.075, len = 0.22, mortar = 0.012;
  const double row = std::floor(v / row_h);
  const double shifted = u + (static_cast<long>(row) & 1 ? 0.5 * len : 0.0);
  const double fu = shifted - std::floor(shifted / len) * len, fv = v - row * row_h;
  margin = std::min({fu, std::abs(fu - mortar), len - fu, fv, std::abs(fv - mortar), row_h - fv});
  return fu < mortar || fv < mortar;
}

TEST(TextureMotion, BrickJointsAreWhereTheGeometryPutsThem) {
  Scene s = parse_scene(testing::room_yaml("wheeled", "sensors: {depth: {noise: false}, color: {pixel_noise: 0}}\n"),
                        "room.yaml");
  SimulationOverrides o;
  o.width = 320;
  o.height = 240;
  o.duration = 2.0;
  const Simulation sim(s, o);
  const CameraModel& cam = sim.true_calibration().camera;
  const Renderer r(sim.geometry(), cam, sim.scene().sensors, 1);
  const Vec3 sh = sim.origin_shift();
  int checked = 0, wrong = 0;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int pose = 0; pose < 12; ++pose) {
    // Looking at the brick wall y = 0 from 0.8-4 m, yawed up to 60°, pitched
    // and rolled a little.
    const double yaw = -std::numbers::pi / 2 + U(rng) * std::numbers::pi / 3;
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(0.2 * U(rng), Vec3::UnitY()) *
                               Eigen::AngleAxisd(0.2 * U(rng), Vec3::UnitX()))
                                  .toRotationMatrix() *
                              R_CtoB();
    const Vec3 p = Vec3(5.0 + 2.0 * U(rng), 2.4 + 1.6 * U(rng), 1.2 + 0.4 * U(rng)) - sh;
    const RenderedFrame f = r.render(R, p, 0);
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x) {
        const Eigen::Vector2d n = cam.undistort(Eigen::Vector2d(x, y));
        const Vec3 dir = R * Vec3(n.x(), n.y(), 1.0);
        const auto h = sim.geometry().cast(p, dir);
        if (!h || h->texture != Texture::kBrick || h->plane_id < 0) continue;
        const double z = h->t, c = std::abs(h->n.dot(dir)) / dir.norm();
        if (z * dir.norm() / cam.fx / std::max(c, 0.25) > 0.02) continue;  // mortar faded (footprint > 2.4 cm)
        double margin = 0.0;
        const bool mortar = brick_mortar(h->u, h->v, margin);
        if (margin < 1e-4) continue;
        const cv::Vec3b bgr = f.color.at<cv::Vec3b>(y, x);
        const bool drawn_mortar = bgr[0] > 0.725 * bgr[2];  // mortar b/r 0.9, brick faces 0.55
        ++checked;
        wrong += drawn_mortar != mortar;
      }
  }
  std::printf(
      "brick pixels checked %d, joint drawn where the geometry has "
      "none or the reverse: %d\n",
      checked, wrong);
  EXPECT_GT(checked, 100000);
  EXPECT_EQ(wrong, 0);
}

}  // namespace
}  // namespace pgdvio::sim
