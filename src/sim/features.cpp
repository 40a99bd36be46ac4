#include "pgdvio/sim/features.hpp"

#include <cmath>
#include <numbers>

#include "pgdvio/sim/depth_noise.hpp"

namespace pgdvio::sim {

namespace {

using Vec3 = Eigen::Vector3d;

constexpr double kMaxVisibleRange = 12.0;  // m: corners farther away are not tracked

}  // namespace

FeatureSimulator::FeatureSimulator(const Simulation& sim, const FeatureOptions& options)
    : sim_(sim), opt_(options) {
  sample_landmarks();
  const CameraModel& cam = sim_.true_calibration().camera;
  const int cols = std::max(2, opt_.plane_grid);
  const int rows = std::max(2, cols * cam.height / cam.width);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const Eigen::Vector2d px((c + 0.5) * cam.width / cols, (r + 0.5) * cam.height / rows);
      const Eigen::Vector2d n = cam.undistort(px);
      grid_rays_C_.emplace_back(n.x(), n.y(), 1.0);
    }
}

void FeatureSimulator::sample_landmarks() {
  std::mt19937_64 rng(stream_seed(sim_.seed(), "landmarks"));
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const SceneGeometry& g = sim_.geometry();
  auto density = [&](Texture t) { return t == Texture::kPlain ? opt_.plain_density : opt_.density; };
  double expected = 0.0;
  for (const Rect& r : g.rects()) expected += r.lu * r.lv * density(r.texture);
  for (const Cyl& c : g.cylinders()) expected += 2.0 * std::numbers::pi * c.r * (c.z1 - c.z0) * density(c.texture);
  const double scale = expected > opt_.max_landmarks ? opt_.max_landmarks / expected : 1.0;
  for (const Rect& r : g.rects()) {
    if (r.mirror) continue;  // what is seen on a mirror belongs to the reflected scene
    const int n = static_cast<int>(std::round(r.lu * r.lv * density(r.texture) * scale));
    for (int i = 0; i < n; ++i) {
      Landmark l;
      l.id = static_cast<int>(landmarks_.size());
      l.p_FinG = r.o + r.eu * (u01(rng) * r.lu) + r.ev * (u01(rng) * r.lv);
      l.plane_id = r.plane_id;
      l.n_G = r.n;
      landmarks_.push_back(l);
    }
  }
  for (const Cyl& c : g.cylinders()) {
    const double area = 2.0 * std::numbers::pi * c.r * (c.z1 - c.z0);
    const int n = static_cast<int>(std::round(area * density(c.texture) * scale));
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * std::numbers::pi * u01(rng);
      Landmark l;
      l.id = static_cast<int>(landmarks_.size());
      l.n_G = Vec3(std::cos(a), std::sin(a), 0.0);
      l.p_FinG = Vec3(c.c.x(), c.c.y(), c.z0 + u01(rng) * (c.z1 - c.z0)) + c.r * l.n_G;
      landmarks_.push_back(l);
    }
  }
}

FeatureFrame FeatureSimulator::frame(std::size_t k) const {
  FeatureFrame f;
  f.index = k;
  f.t = sim_.frame_stamp(k);
  f.t_capture = sim_.frame_capture_time(k);
  f.camera = sim_.camera_at_frame(k);
  f.imu_state = sim_.imu_state_at(f.t_capture);
  std::mt19937_64 rng(stream_seed(sim_.seed(), "features") + k);
  measure_points(f, rng);
  measure_planes(f);
  return f;
}

void FeatureSimulator::measure_points(FeatureFrame& f, std::mt19937_64& rng) const {
  const CameraModel& cam = sim_.true_calibration().camera;
  const DepthOptions& d = sim_.scene().sensors.depth;
  const Eigen::Matrix3d R_GtoC = f.camera.R_CtoG.transpose();
  const Vec3& o = f.camera.p_CinG;
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (const Landmark& l : landmarks_) {
    const Vec3 ray = l.p_FinG - o;
    const double dist = ray.norm();
    if (dist > kMaxVisibleRange) continue;
    const Vec3 p_C = R_GtoC * ray;
    const auto px = cam.project(p_C, 0.05);
    if (!px || !cam.in_image(*px, opt_.image_border)) continue;
    // Occluded when anything is hit before the landmark's own surface (0.1 mm tolerance).
    if (sim_.geometry().cast(o, ray, 1e-9, 1.0 - 1e-4 / dist)) continue;
    PointMeasurement m;
    m.id = l.id;
    m.p_FinC = p_C;
    m.pixel_true = *px;
    m.pixel = *px;
    if (opt_.pixel_sigma > 0.0) m.pixel += opt_.pixel_sigma * Eigen::Vector2d(n01(rng), n01(rng));
    m.depth_true = p_C.z();
    const double theta = std::acos(std::min(1.0, std::abs(l.n_G.dot(ray)) / dist));
    const bool in_range = p_C.z() >= d.min_range && p_C.z() <= d.max_range;
    if (!opt_.depth_noise) {
      m.depth = in_range ? p_C.z() : 0.0;
    } else {
      const double noisy = quantize_mm(p_C.z() + axial_depth_sigma(p_C.z(), theta) * n01(rng));
      const bool lost = theta > d.grazing_deg * std::numbers::pi / 180.0 || u01(rng) < d.dropout;
      m.depth = in_range && !lost ? noisy : 0.0;
    }
    f.points.push_back(m);
  }
}

void FeatureSimulator::measure_planes(FeatureFrame& f) const {
  const auto& planes = sim_.geometry().planes();
  std::vector<int> count(planes.size(), 0);
  const Eigen::Matrix3d& R = f.camera.R_CtoG;
  for (const Vec3& r : grid_rays_C_)
    if (const auto hit = sim_.geometry().cast(f.camera.p_CinG, R * r); hit && hit->plane_id >= 0)
      ++count[hit->plane_id];
  for (std::size_t i = 0; i < planes.size(); ++i) {
    const double frac = static_cast<double>(count[i]) / static_cast<double>(grid_rays_C_.size());
    if (count[i] == 0 || frac < opt_.min_plane_fraction) continue;
    PlaneMeasurement m;
    m.id = planes[i].id;
    m.n_C = R.transpose() * planes[i].n;
    m.d_C = planes[i].d - planes[i].n.dot(f.camera.p_CinG);
    if (m.d_C < 0.0) {
      m.n_C = -m.n_C;
      m.d_C = -m.d_C;
    }
    m.image_fraction = frac;
    f.planes.push_back(m);
  }
}

}  // namespace pgdvio::sim
