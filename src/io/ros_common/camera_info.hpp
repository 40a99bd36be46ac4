#pragma once
// sensor_msgs/CameraInfo (ROS 1 and ROS 2 have the same fields; RealSense SDK recordings write it
// with their own distortion names) turned into the estimator's CameraModel.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "pgdvio/core/camera.hpp"
#include "ros_image.hpp"

namespace pgdvio::ros_common {

struct CameraInfo {
  std::uint32_t height = 0;
  std::uint32_t width = 0;
  std::string distortion_model;
  std::vector<double> d;
  std::array<double, 9> k{};  ///< row-major [fx 0 cx; 0 fy cy; 0 0 1]
};

/// The camera of a CameraInfo. Distortion models: ROS "plumb_bob" and "rational_polynomial"
/// (whose k4..k6 must be 0), "equidistant"; RealSense "None", "Brown Conrady", "Modified Brown
/// Conrady", "Kannala Brandt4", and "Inverse Brown Conrady" (coefficients of the pixel -> ray
/// direction, fitted here to the forward radtan model; see fit_forward_radtan). InputError
/// through `ref` for a size or focal length of 0 or another model.
CameraModel camera_from_info(const CameraInfo& info, const MessageRef& ref);

/// The radtan coefficients whose forward model best matches (least squares over a grid spanning
/// the image) a RealSense inverse Brown-Conrady model with coefficients c = [k1 k2 p1 p2 k3]
/// mapping distorted normalized coordinates to undistorted ones. `max_error_px` receives the
/// largest pixel difference on the grid. The forward model is linear in its coefficients, so
/// the fit is one 5x5 solve.
CameraModel fit_forward_radtan(const CameraModel& pinhole, const std::array<double, 5>& c,
                               double* max_error_px);

}  // namespace pgdvio::ros_common
