#pragma once
// Depth registration: a depth image taken by the depth camera, re-expressed as the depth the
// color camera would see at each of its pixels. RealSense SDK recordings store depth in the depth
// camera (the SDK aligns only at run time), while the estimator wants depth registered to color.
#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "pgdvio/core/camera.hpp"

namespace pgdvio {

class DepthRegistration {
 public:
  /// `R_DtoC`, `p_DinC`: the depth camera's pose in the color camera (p_C = R_DtoC p_D + p_DinC).
  DepthRegistration(const CameraModel& depth_camera, const CameraModel& color_camera,
                    const Eigen::Matrix3d& R_DtoC, const Eigen::Vector3d& p_DinC);

  /// CV_32FC1 metres of the depth camera's size -> CV_32FC1 metres along the color camera's axis,
  /// of the color camera's size; 0 where no depth lands. Each depth pixel covers the color pixels
  /// within its footprint there (its projection +- half a pixel scaled to the color camera, so a
  /// coarser depth image leaves no holes); where several land on one color pixel the nearest
  /// wins, as an occluding surface does.
  cv::Mat apply(const cv::Mat& depth) const;

  const CameraModel& depth_camera() const { return depth_; }
  const CameraModel& color_camera() const { return color_; }

 private:
  CameraModel depth_;
  CameraModel color_;
  Eigen::Matrix3d R_DtoC_;
  Eigen::Vector3d p_DinC_;
  /// Normalized rays (x/z, y/z) of the depth image's pixels, row major; NaN where the lens model
  /// has no inverse.
  std::vector<Eigen::Vector2d> center_rays_;
};

}  // namespace pgdvio
