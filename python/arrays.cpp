#include "arrays.hpp"

#include <cstring>
#include <string>

namespace pgdvio::python {

std::vector<ImuSample> imu_rows(const py::array_t<double, py::array::c_style | py::array::forcecast>& rows) {
  const bool one = rows.ndim() == 1;
  if (!(one && rows.shape(0) == 7) && !(rows.ndim() == 2 && rows.shape(1) == 7))
    throw py::value_error("IMU rows must have shape (7,) or (N, 7): t_s, gx, gy, gz, ax, ay, az");
  const py::ssize_t n = one ? 1 : rows.shape(0);
  const double* d = rows.data();
  std::vector<ImuSample> out(static_cast<std::size_t>(n));
  for (py::ssize_t i = 0; i < n; ++i, d += 7) {
    out[i].t = seconds_to_ns(d[0]);
    out[i].gyro = Eigen::Vector3d(d[1], d[2], d[3]);
    out[i].accel = Eigen::Vector3d(d[4], d[5], d[6]);
  }
  return out;
}

py::array_t<double> imu_row(const ImuSample& s) {
  py::array_t<double> r(7);
  double* d = r.mutable_data();
  d[0] = ns_to_seconds(s.t);
  for (int i = 0; i < 3; ++i) d[1 + i] = s.gyro[i], d[4 + i] = s.accel[i];
  return r;
}

namespace {

/// A copy of a 2-D (or H x W x 3) C-contiguous array as a cv::Mat of `type`.
cv::Mat copy_mat(const py::array& a, int type) {
  const py::array c = py::array::ensure(a, py::array::c_style);
  cv::Mat m(static_cast<int>(c.shape(0)), static_cast<int>(c.shape(1)), type);
  std::memcpy(m.data, c.data(), m.total() * m.elemSize());
  return m;
}

}  // namespace

cv::Mat color_image(const py::array& a) {
  if (!py::isinstance<py::array_t<std::uint8_t>>(a) || !(a.ndim() == 2 || (a.ndim() == 3 && a.shape(2) == 3)))
    throw py::value_error("colour must be uint8 of shape (H, W) or (H, W, 3), BGR");
  return copy_mat(a, a.ndim() == 2 ? CV_8UC1 : CV_8UC3);
}

cv::Mat depth_image(const py::array& a) {
  if (a.ndim() != 2) throw py::value_error("depth must have shape (H, W)");
  if (py::isinstance<py::array_t<float>>(a)) return copy_mat(a, CV_32FC1);
  if (py::isinstance<py::array_t<std::uint16_t>>(a)) return copy_mat(a, CV_16UC1);
  throw py::value_error("depth must be float32 (metres) or uint16 (1/depth_scale metres)");
}

py::array image_array(const cv::Mat& m) {
  const cv::Mat c = m.isContinuous() ? m : m.clone();
  std::vector<py::ssize_t> shape{c.rows, c.cols};
  if (c.channels() > 1) shape.push_back(c.channels());
  py::array out;
  switch (c.depth()) {
    case CV_8U: out = py::array_t<std::uint8_t>(shape); break;
    case CV_16U: out = py::array_t<std::uint16_t>(shape); break;
    case CV_32F: out = py::array_t<float>(shape); break;
    default: throw py::value_error("unsupported image type");
  }
  std::memcpy(out.mutable_data(), c.data, c.total() * c.elemSize());
  return out;
}

namespace {

py::array_t<double> rows_of(std::size_t n, const auto& row) {
  py::array_t<double> out({static_cast<py::ssize_t>(n), py::ssize_t{8}});
  double* d = out.mutable_data();
  for (std::size_t i = 0; i < n; ++i, d += 8) {
    const auto [t, p, q] = row(i);
    const double v[8] = {ns_to_seconds(t), p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()};
    std::memcpy(d, v, sizeof v);
  }
  return out;
}

}  // namespace

py::array_t<double> pose_rows(const std::vector<PoseRow>& poses) {
  return rows_of(poses.size(), [&](std::size_t i) { return std::tuple(poses[i].t, poses[i].p_BinW, poses[i].q_BtoW); });
}

py::array_t<double> trajectory_rows(const Trajectory& t) {
  return rows_of(t.size(), [&](std::size_t i) { return std::tuple(t.stamps[i], t.p_BinW[i], t.q_BtoW[i]); });
}

Trajectory rows_trajectory(const py::array_t<double, py::array::c_style | py::array::forcecast>& rows) {
  if (rows.ndim() != 2 || rows.shape(1) != 8)
    throw py::value_error("trajectory rows must have shape (N, 8): t_s, px, py, pz, qx, qy, qz, qw");
  Trajectory t;
  const double* d = rows.data();
  for (py::ssize_t i = 0; i < rows.shape(0); ++i, d += 8) {
    const Eigen::Quaterniond q(d[7], d[4], d[5], d[6]);
    if (!(q.norm() > 0)) throw py::value_error("trajectory row " + std::to_string(i) + ": zero quaternion");
    const Timestamp stamp = seconds_to_ns(d[0]);
    if (!t.empty() && stamp <= t.stamps.back())
      throw py::value_error("trajectory row " + std::to_string(i) + ": stamp not after the previous one");
    t.push_back(stamp, Eigen::Vector3d(d[1], d[2], d[3]), q.normalized());
  }
  return t;
}

PoseFrame pose_frame(const std::string& name) {
  if (name == "camera") return PoseFrame::kCamera;
  if (name == "imu") return PoseFrame::kImu;
  throw py::value_error("pose frame must be 'camera' or 'imu', got '" + name + "'");
}

}  // namespace pgdvio::python
