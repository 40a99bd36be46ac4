#pragma once
// Pinhole camera with optional radial-tangential (radtan, OpenCV k1 k2 p1 p2) distortion.
// Intrinsics vector λ (the paper's λ_C, Eq. (3)) = [fx fy cx cy k1 k2 p1 p2].
#include <Eigen/Core>
#include <optional>

namespace pgdvio {

struct CameraModel {
  int width = 640;    ///< image width, pixels
  int height = 480;   ///< image height, pixels
  double fx = 0.0;    ///< focal length x, pixels
  double fy = 0.0;    ///< focal length y, pixels
  double cx = 0.0;    ///< principal point x, pixels
  double cy = 0.0;    ///< principal point y, pixels
  double k1 = 0.0;    ///< radial distortion coefficient
  double k2 = 0.0;    ///< radial distortion coefficient
  double p1 = 0.0;    ///< tangential distortion coefficient
  double p2 = 0.0;    ///< tangential distortion coefficient

  static constexpr int kNumIntrinsics = 8;
  using Intrinsics = Eigen::Matrix<double, kNumIntrinsics, 1>;

  bool has_distortion() const { return k1 != 0.0 || k2 != 0.0 || p1 != 0.0 || p2 != 0.0; }
  Intrinsics intrinsics() const;
  void set_intrinsics(const Intrinsics& lambda);

  /// Normalized image coordinates (x/z, y/z) -> distorted pixel.
  Eigen::Vector2d distort_and_project(const Eigen::Vector2d& uv_norm) const;

  /// As above, with Jacobians of the pixel w.r.t. the normalized point (2x2) and λ (2x8).
  Eigen::Vector2d distort_and_project(const Eigen::Vector2d& uv_norm, Eigen::Matrix2d* d_pix_d_norm,
                                      Eigen::Matrix<double, 2, kNumIntrinsics>* d_pix_d_lambda) const;

  /// Pixel -> undistorted normalized coordinates (iterative inverse of the distortion).
  Eigen::Vector2d undistort(const Eigen::Vector2d& pixel) const;

  /// Point in {C} -> pixel; nullopt if behind the camera (z <= min_depth).
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_inC, double min_depth = 1e-6) const;

  /// Pixel + depth along the optical axis (z, metres) -> point in {C}.
  Eigen::Vector3d unproject(const Eigen::Vector2d& pixel, double depth_z) const;

  bool in_image(const Eigen::Vector2d& pixel, double border = 0.0) const {
    return pixel.x() >= border && pixel.y() >= border && pixel.x() <= width - 1 - border &&
           pixel.y() <= height - 1 - border;
  }
};

}  // namespace pgdvio
