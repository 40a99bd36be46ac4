#include "pgdvio/io/depth_registration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pgdvio/core/assert.hpp"

namespace pgdvio {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::Vector2d corner_ray(const CameraModel& cam, double u, double v) {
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
  corner_rays_.reserve(static_cast<std::size_t>(depth_.width + 1) * (depth_.height + 1));
  for (int j = 0; j <= depth_.height; ++j)
    for (int i = 0; i <= depth_.width; ++i) corner_rays_.push_back(corner_ray(depth_, i - 0.5, j - 0.5));
}

cv::Mat DepthRegistration::apply(const cv::Mat& depth) const {
  PGDVIO_ASSERT(depth.type() == CV_32FC1 && depth.cols == depth_.width && depth.rows == depth_.height);
  constexpr float kEmpty = std::numeric_limits<float>::infinity();
  cv::Mat out(color_.height, color_.width, CV_32FC1, cv::Scalar(kEmpty));
  const int stride = depth_.width + 1;
  // A corner at depth z maps to the color pixel of R (z ray) + p; its center's z is the depth.
  const auto to_color = [&](const Eigen::Vector2d& ray, double z) -> std::optional<Eigen::Vector2d> {
    if (!std::isfinite(ray.x())) return std::nullopt;
    return color_.project(R_DtoC_ * Eigen::Vector3d(ray.x() * z, ray.y() * z, z) + p_DinC_);
  };
  for (int v = 0; v < depth_.height; ++v) {
    const float* row = depth.ptr<float>(v);
    for (int u = 0; u < depth_.width; ++u) {
      const double z = row[u];
      if (!(z > 0.0)) continue;
      const auto a = to_color(corner_rays_[v * stride + u], z);
      const auto b = to_color(corner_rays_[(v + 1) * stride + u + 1], z);
      if (!a || !b) continue;
      const Eigen::Vector2d center_ray = 0.5 * (corner_rays_[v * stride + u] + corner_rays_[(v + 1) * stride + u + 1]);
      const double z_c = (R_DtoC_.row(2).dot(Eigen::Vector3d(center_ray.x() * z, center_ray.y() * z, z))) + p_DinC_.z();
      if (!(z_c > 0.0)) continue;
      // The color pixels whose centers lie inside the footprint: neighbouring depth pixels share
      // corners, so the footprints tile the color image and each center gets one of them.
      const int x0 = std::max(0, static_cast<int>(std::ceil(std::min(a->x(), b->x()))));
      const int x1 = std::min(color_.width - 1, static_cast<int>(std::floor(std::max(a->x(), b->x()))));
      const int y0 = std::max(0, static_cast<int>(std::ceil(std::min(a->y(), b->y()))));
      const int y1 = std::min(color_.height - 1, static_cast<int>(std::floor(std::max(a->y(), b->y()))));
      for (int y = y0; y <= y1; ++y) {
        float* dst = out.ptr<float>(y);
        for (int x = x0; x <= x1; ++x) dst[x] = std::min(dst[x], static_cast<float>(z_c));
      }
    }
  }
  out.setTo(0.0f, out == kEmpty);
  return out;
}

}  // namespace pgdvio
