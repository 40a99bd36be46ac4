#include "pgdvio/io/depth_registration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pgdvio/core/assert.hpp"

namespace pgdvio {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::Vector2d pixel_ray(const CameraModel& cam, double u, double v) {
  if (!cam.has_distortion()) return {(u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy};
  const auto ray = cam.try_undistort({u, v});
  return ray ? *ray : Eigen::Vector2d(kNaN, kNaN);
}

}  // namespace

DepthRegistration::DepthRegistration(const CameraModel& depth_camera, const CameraModel& color_camera,
                                     const Eigen::Matrix3d& R_DtoC, const Eigen::Vector3d& p_DinC)
    : depth_(depth_camera), color_(color_camera), R_DtoC_(R_DtoC), p_DinC_(p_DinC) {
  PGDVIO_ASSERT(depth_.width > 0 && depth_.height > 0 && depth_.fx > 0 && depth_.fy > 0);
  PGDVIO_ASSERT(color_.width > 0 && color_.height > 0 && color_.fx > 0 && color_.fy > 0);
  center_rays_.reserve(static_cast<std::size_t>(depth_.width) * depth_.height);
  for (int v = 0; v < depth_.height; ++v)
    for (int u = 0; u < depth_.width; ++u) center_rays_.push_back(pixel_ray(depth_, u, v));
}

cv::Mat DepthRegistration::apply(const cv::Mat& depth) const {
  PGDVIO_ASSERT(depth.type() == CV_32FC1 && depth.cols == depth_.width && depth.rows == depth_.height);
  constexpr float kEmpty = std::numeric_limits<float>::infinity();
  cv::Mat out(color_.height, color_.width, CV_32FC1, cv::Scalar(kEmpty));
  // A depth pixel's footprint in the color image: its center's projection +- half a depth pixel
  // scaled by the focal ratio and the depth ratio (the lens' local scale change is ignored: it is
  // under 1% across D4xx images, and one projection per pixel instead of two halves the cost).
  const double half_x = 0.5 * color_.fx / depth_.fx, half_y = 0.5 * color_.fy / depth_.fy;
  for (int v = 0; v < depth_.height; ++v) {
    const float* row = depth.ptr<float>(v);
    const Eigen::Vector2d* rays = &center_rays_[static_cast<std::size_t>(v) * depth_.width];
    for (int u = 0; u < depth_.width; ++u) {
      const double z = row[u];
      if (!(z > 0.0) || !std::isfinite(rays[u].x())) continue;
      const Eigen::Vector3d p_inC = R_DtoC_ * Eigen::Vector3d(rays[u].x() * z, rays[u].y() * z, z) + p_DinC_;
      const auto c = color_.project(p_inC);
      if (!c) continue;
      const double scale = z / p_inC.z();
      // The color pixels whose centers lie inside the footprint: neighbouring depth pixels'
      // footprints meet, so they tile the color image and each center gets one of them.
      const int x0 = std::max(0, static_cast<int>(std::ceil(c->x() - half_x * scale)));
      const int x1 = std::min(color_.width - 1, static_cast<int>(std::floor(c->x() + half_x * scale)));
      const int y0 = std::max(0, static_cast<int>(std::ceil(c->y() - half_y * scale)));
      const int y1 = std::min(color_.height - 1, static_cast<int>(std::floor(c->y() + half_y * scale)));
      const auto z_c = static_cast<float>(p_inC.z());
      for (int y = y0; y <= y1; ++y) {
        float* dst = out.ptr<float>(y);
        for (int x = x0; x <= x1; ++x) dst[x] = std::min(dst[x], z_c);
      }
    }
  }
  out.setTo(0.0f, out == kEmpty);
  return out;
}

}  // namespace pgdvio
