#pragma once
// RGB-D rendering by ray casting: every pixel's ray (precomputed once, undistorted when the
// camera has radtan distortion) is intersected analytically with the primitives whose screen
// bounding box covers it. Colour comes from procedural textures under ceiling lights with
// distance falloff, a slowly varying exposure and pixel noise; depth goes through the depth
// camera model (depth_noise.hpp): lateral jitter, axial noise with the incidence term, 1 mm
// quantization, valid range, holes at depth edges and grazing angles, random dropout. Mirror
// walls reflect the ray, so their depth is that of the reflected scene (wrong, as on a real
// sensor).
#include <opencv2/core/mat.hpp>
#include <vector>

#include "pgdvio/core/camera.hpp"
#include "pgdvio/sim/geometry.hpp"
#include "pgdvio/sim/sensor_options.hpp"

namespace pgdvio::sim {

struct RenderedFrame {
  cv::Mat color;       ///< CV_8UC3, BGR
  cv::Mat depth;       ///< CV_32FC1, measured z in metres (noisy, quantized), 0 = no value
  cv::Mat depth_true;  ///< CV_32FC1, exact z of the first surface, 0 = nothing hit (only with truth)
  cv::Mat plane_id;    ///< CV_32SC1, PlaneGt id of the first surface, −1 = none/curved (only with truth)
};

/// A camera pose for a band of image rows.
struct CameraPose {
  Eigen::Matrix3d R_CtoG = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_CinG = Eigen::Vector3d::Zero();
};

/// Which images a render produces (the others are left empty).
enum class RenderOutput { kColorAndDepth, kColor, kDepth };

class Renderer {
 public:
  /// `geometry` must outlive the renderer; `camera` is the true camera model.
  Renderer(const SceneGeometry& geometry, const CameraModel& camera, const SensorOptions& sensors,
           std::uint64_t seed);

  /// Renders the view of a camera at R_CtoG, p_CinG. The noise depends on (seed, frame_index)
  /// only, so frames can be rendered in any order. `with_truth` adds depth_true and plane_id.
  RenderedFrame render(const Eigen::Matrix3d& R_CtoG, const Eigen::Vector3d& p_CinG,
                       std::size_t frame_index, bool with_truth = false) const;

  /// Renders rows [j·rows_per_band, (j + 1)·rows_per_band) from band_poses[j] (a rolling
  /// shutter); the last pose covers any remaining rows. With one pose and RenderOutput::
  /// kColorAndDepth this is render(). Truth images take each row's band pose.
  RenderedFrame render_rows(const std::vector<CameraPose>& band_poses, int rows_per_band,
                            std::size_t frame_index, RenderOutput what, bool with_truth = false) const;

  const CameraModel& camera() const { return cam_; }

  /// Per-channel (b, g, r) gain of frame k: 255 × exposure × white balance (ColorOptions).
  Eigen::Vector3d color_gains(std::size_t frame_index) const;

 private:
  struct Buffers;
  void raster_rects(const Eigen::Matrix3d& R_GtoC, const Eigen::Vector3d& o, int y0, int y1, Buffers& b) const;
  void raster_cylinders(const Eigen::Matrix3d& R_CtoG, const Eigen::Vector3d& o, int y0, int y1, Buffers& b) const;
  void resolve_mirrors(const Eigen::Matrix3d& R_CtoG, const Eigen::Vector3d& o, int y0, int y1, Buffers& b) const;
  void shade(const Eigen::Matrix3d& R_CtoG, const Eigen::Vector3d& o, std::size_t frame_index, int y0, int y1,
             Buffers& b) const;
  /// Area sampling over geometry edges: rows [y0, y1)' pixels whose neighbours show another
  /// primitive average their samples' rays cast against the primitives around them.
  void shade_edges(const Eigen::Matrix3d& R_CtoG, const Eigen::Vector3d& o, std::size_t frame_index, int y0, int y1,
                   Buffers& b) const;
  void apply_depth_model(Buffers& b, std::size_t frame_index, cv::Mat& depth) const;
  void apply_sensor_artefacts(const Buffers& b, std::size_t frame_index, cv::Mat& depth) const;
  void write_truth(const std::vector<CameraPose>& band_poses, int rows_per_band, const Buffers& b,
                   RenderedFrame& out) const;
  bool screen_box(const std::vector<Eigen::Vector3d>& corners_C, int box[4]) const;
  bool distorted_box(double x0, double y0, double x1, double y1, int box[4]) const;

  const SceneGeometry& geo_;
  CameraModel cam_;
  SensorOptions opt_;
  std::uint64_t seed_;
  bool has_mirror_ = false;           ///< any mirror wall (they take a slower per-pixel path)
  std::vector<float> ray_x_, ray_y_;  ///< undistorted normalized coordinates per pixel
  std::vector<float> ray_norm_;       ///< |(x, y, 1)| per pixel
  /// Area sampling (CameraOptions::area_samples > 1; empty otherwise): the samples' offsets
  /// from the pixel centre (pixels) and the derivatives of the ray along the image's x and y.
  std::vector<float> area_a_, area_b_;
  std::vector<float> ray_xx_, ray_xy_, ray_yx_, ray_yy_;
  std::vector<float> gauss_;          ///< table of standard normal samples (mean 0, variance 1 exactly)
  std::vector<float> ratio_of_cos_;   ///< θ/(π/2 − θ) of the incidence angle, over cos θ in bins
  /// Distorted cameras: range of the normalized ray coordinates over each row (y) and column (x),
  /// which bounds the pixels a primitive's normalized bounding box can cover.
  std::vector<float> row_lo_, row_hi_, col_lo_, col_hi_;
  bool ranges_monotone_ = false;  ///< the ranges grow along the image (bisection finds the box)
};

}  // namespace pgdvio::sim
