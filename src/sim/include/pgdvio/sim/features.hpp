#pragma once
// Feature-level measurements for estimator tests, without rendering images.
//
// A fixed set of 3D landmarks lies on the scene's surfaces (walls, floor, ceiling, boxes,
// cylinders; fewer on `plain` textures, as a corner detector would find; none on mirrors,
// which the feature level does not model). For every frame of
// the Simulation the generator reports
//  - each visible landmark: id, pixel (with Gaussian noise) and depth z along the optical axis
//    (with the depth camera's noise model, or 0 when the depth camera would have no value);
//  - each visible planar surface: id and its true parameters in {C} (n_C·x = d_C, d_C >= 0);
//  - the true camera motion and IMU state at the exposure time.
// Together with Simulation::imu() (the IMU readings) this is everything a filter consumes.
//
//   pgdvio::sim::Simulation sim(pgdvio::sim::load_scene("scenes/office.yaml"));
//   pgdvio::sim::FeatureSimulator feats(sim);
//   for (std::size_t k = 0; k < feats.frame_count(); ++k) {
//     const pgdvio::sim::FeatureFrame f = feats.frame(k);   // deterministic for (seed, k)
//     for (const auto& p : f.points) { /* p.id, p.pixel, p.depth */ }
//   }
#include <cstdint>
#include <vector>

#include "pgdvio/sim/simulation.hpp"

namespace pgdvio::sim {

struct FeatureOptions {
  double density = 6.0;          ///< landmarks per m² on textured surfaces
  double plain_density = 0.5;    ///< landmarks per m² on `plain` surfaces
  int max_landmarks = 200000;    ///< cap on the number of landmarks
  double pixel_sigma = 0.5;      ///< std of the pixel noise, pixels (0 = exact)
  bool depth_noise = true;       ///< apply the depth noise model (false: exact depth, no holes)
  double image_border = 2.0;     ///< landmarks closer than this to the image edge are not seen, pixels
  int plane_grid = 32;           ///< rays per image row when measuring which planes are visible
  double min_plane_fraction = 0.02;  ///< a plane is reported when it covers this share of the image

  template <class V> void visit(V& v) {
    v("density", density, "landmarks per m^2 on textured surfaces");
    v("plain_density", plain_density, "landmarks per m^2 on plain surfaces");
    v("max_landmarks", max_landmarks, "cap on the number of landmarks");
    v("pixel_sigma", pixel_sigma, "std of the pixel noise, pixels");
    v("depth_noise", depth_noise, "apply the depth noise model");
    v("image_border", image_border, "landmarks nearer the image edge are not seen, pixels");
    v("plane_grid", plane_grid, "rays per image row for plane visibility");
    v("min_plane_fraction", min_plane_fraction, "share of the image a reported plane covers");
  }
};

/// A 3D point on a surface of the scene.
struct Landmark {
  int id = 0;
  Eigen::Vector3d p_FinG = Eigen::Vector3d::Zero();
  int plane_id = -1;  ///< the planar surface it lies on, -1 on a cylinder's curved side
  Eigen::Vector3d n_G = Eigen::Vector3d::UnitZ();  ///< surface normal (either side), {G}
};

struct PointMeasurement {
  int id = 0;                                          ///< Landmark::id
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();     ///< measured (noisy, distorted) pixel
  Eigen::Vector2d pixel_true = Eigen::Vector2d::Zero();///< exact projection
  double depth = 0.0;       ///< measured z along the optical axis, m; 0 = invalid
  double depth_true = 0.0;  ///< exact z, m
  Eigen::Vector3d p_FinC = Eigen::Vector3d::Zero();    ///< exact point in {C}
};

struct PlaneMeasurement {
  int id = 0;                                      ///< PlaneGt::id (planes_gt.json)
  Eigen::Vector3d n_C = Eigen::Vector3d::UnitZ();  ///< unit normal in {C}
  double d_C = 0.0;                                ///< n_C·x = d_C for x on the plane, d_C >= 0
  double image_fraction = 0.0;                     ///< share of the image it covers
};

struct FeatureFrame {
  std::size_t index = 0;
  Timestamp t = 0;          ///< camera clock stamp (as an RgbdFrame would carry)
  Timestamp t_capture = 0;  ///< IMU clock exposure time
  CameraMotion camera;      ///< true pose of {C} in {G} and its rates
  ImuStateGt imu_state;     ///< true IMU state at t_capture
  std::vector<PointMeasurement> points;
  std::vector<PlaneMeasurement> planes;
};

class FeatureSimulator {
 public:
  /// `sim` must outlive the generator.
  explicit FeatureSimulator(const Simulation& sim, const FeatureOptions& options = {});

  const std::vector<Landmark>& landmarks() const { return landmarks_; }
  std::size_t frame_count() const { return sim_.frame_count(); }
  /// Measurements of frame k; the noise depends only on (seed, k).
  FeatureFrame frame(std::size_t k) const;

 private:
  void sample_landmarks();
  void measure_points(FeatureFrame& f, std::mt19937_64& rng) const;
  void measure_planes(FeatureFrame& f) const;

  const Simulation& sim_;
  FeatureOptions opt_;
  std::vector<Landmark> landmarks_;
  std::vector<Eigen::Vector3d> grid_rays_C_;  ///< (x, y, 1) rays for plane visibility
};

}  // namespace pgdvio::sim
