#include "camera_info.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace pgdvio::ros_common {
namespace {

constexpr int kFitGrid = 21;             // samples per image axis for the inverse-model fit
// Largest pixel error of the fit still used: a tenth of the 1 px nominal reprojection noise of a
// point measurement (PointUpdaterOptions::pixel_sigma). D455-like coefficients fit to 0.067 px.
constexpr double kMaxFitErrorPx = 0.1;

double coefficient(const std::vector<double>& d, std::size_t i) { return i < d.size() ? d[i] : 0.0; }

bool all_zero(const std::vector<double>& d, std::size_t from) {
  for (std::size_t i = from; i < d.size(); ++i)
    if (d[i] != 0.0) return false;
  return true;
}

void set_radtan(const std::vector<double>& d, CameraModel& cam) {
  cam.distortion = DistortionModel::kRadtan;
  cam.k1 = coefficient(d, 0);
  cam.k2 = coefficient(d, 1);
  cam.p1 = coefficient(d, 2);
  cam.p2 = coefficient(d, 3);
  cam.k3 = coefficient(d, 4);
}

}  // namespace

CameraModel fit_forward_radtan(const CameraModel& pinhole, const std::array<double, 5>& c,
                               double* max_error_px) {
  // Grid of distorted pixels -> (inverse model) undistorted rays u; then the forward model
  // x_d = u (1 + k1 r² + k2 r⁴ + k3 r⁶) + [2 p1 uv + p2 (r² + 2u²); p1 (r² + 2v²) + 2 p2 uv].
  Eigen::Matrix<double, 5, 5> A = Eigen::Matrix<double, 5, 5>::Zero();
  Eigen::Matrix<double, 5, 1> b = Eigen::Matrix<double, 5, 1>::Zero();
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> samples;  // (undistorted, distorted)
  for (int j = 0; j < kFitGrid; ++j)
    for (int i = 0; i < kFitGrid; ++i) {
      const double px = (pinhole.width - 1) * i / (kFitGrid - 1.0);
      const double py = (pinhole.height - 1) * j / (kFitGrid - 1.0);
      const Eigen::Vector2d x((px - pinhole.cx) / pinhole.fx, (py - pinhole.cy) / pinhole.fy);
      const double r2 = x.squaredNorm();
      const double f = 1 + c[0] * r2 + c[1] * r2 * r2 + c[4] * r2 * r2 * r2;
      const Eigen::Vector2d u(x.x() * f + 2 * c[2] * x.x() * x.y() + c[3] * (r2 + 2 * x.x() * x.x()),
                              x.y() * f + 2 * c[3] * x.x() * x.y() + c[2] * (r2 + 2 * x.y() * x.y()));
      samples.emplace_back(u, x);
      const double s2 = u.squaredNorm();
      Eigen::Matrix<double, 2, 5> J;  // columns: k1 k2 p1 p2 k3
      J << u.x() * s2, u.x() * s2 * s2, 2 * u.x() * u.y(), s2 + 2 * u.x() * u.x(), u.x() * s2 * s2 * s2,
          u.y() * s2, u.y() * s2 * s2, s2 + 2 * u.y() * u.y(), 2 * u.x() * u.y(), u.y() * s2 * s2 * s2;
      A += J.transpose() * J;
      b += J.transpose() * (x - u);
    }
  const Eigen::Matrix<double, 5, 1> k = A.ldlt().solve(b);
  CameraModel cam = pinhole;
  set_radtan({k(0), k(1), k(2), k(3), k(4)}, cam);
  double worst = 0.0;
  for (const auto& [u, x] : samples) {
    const Eigen::Vector2d pixel(pinhole.fx * x.x() + pinhole.cx, pinhole.fy * x.y() + pinhole.cy);
    worst = std::max(worst, (cam.distort_and_project(u) - pixel).norm());
  }
  if (max_error_px) *max_error_px = worst;
  return cam;
}

CameraModel camera_from_info(const CameraInfo& info, const MessageRef& ref) {
  CameraModel cam;
  cam.width = static_cast<int>(info.width);
  cam.height = static_cast<int>(info.height);
  cam.fx = info.k[0];
  cam.cx = info.k[2];
  cam.fy = info.k[4];
  cam.cy = info.k[5];
  if (cam.width <= 0 || cam.height <= 0) ref.fail("camera_info has image size 0");
  if (!(cam.fx > 0.0) || !(cam.fy > 0.0)) ref.fail("camera_info has no focal length (K is zero)");
  const std::string& m = info.distortion_model;
  const std::vector<double>& d = info.d;
  if (m == "plumb_bob" || m == "Brown Conrady" || m == "Modified Brown Conrady" ||
      (m == "rational_polynomial" && all_zero(d, 5))) {
    set_radtan(d, cam);
  } else if (m == "None" || m.empty() || (m == "Inverse Brown Conrady" && all_zero(d, 0))) {
    cam.distortion = DistortionModel::kRadtan;  // pinhole
  } else if (m == "equidistant" || m == "Kannala Brandt4") {
    cam.distortion = DistortionModel::kEquidistant;
    cam.k1 = coefficient(d, 0);
    cam.k2 = coefficient(d, 1);
    cam.k3 = coefficient(d, 2);
    cam.k4 = coefficient(d, 3);
  } else if (m == "Inverse Brown Conrady") {
    double error = 0.0;
    cam = fit_forward_radtan(cam, {coefficient(d, 0), coefficient(d, 1), coefficient(d, 2),
                                   coefficient(d, 3), coefficient(d, 4)}, &error);
    if (error > kMaxFitErrorPx)
      ref.fail("its Inverse Brown Conrady distortion has no close forward radtan model (fit error " +
               std::to_string(error) + " px); give sensors.camera in a config");
  } else {
    ref.fail("camera_info distortion model '" + one_line(m) + "' is not supported (plumb_bob, "
             "equidistant, or the RealSense models)");
  }
  return cam;
}

}  // namespace pgdvio::ros_common
