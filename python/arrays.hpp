#pragma once
// numpy arrays <-> pgdvio's measurement and pose types. Stamps are float seconds in arrays
// (double: 0.2 µs resolution at Unix-epoch times), nanoseconds inside.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <opencv2/core/mat.hpp>
#include <vector>

#include "pgdvio/core/sensor_data.hpp"
#include "pgdvio/io/trajectory.hpp"
#include "pgdvio/odometry.hpp"

namespace pgdvio::python {

namespace py = pybind11;

/// Rows [t_s, gx, gy, gz, ax, ay, az] (one row of shape (7,) or N rows (N, 7)) -> samples.
std::vector<ImuSample> imu_rows(const py::array_t<double, py::array::c_style | py::array::forcecast>& rows);
/// A sample as a row (7,).
py::array_t<double> imu_row(const ImuSample& s);
/// HxW or HxWx3 uint8 -> CV_8UC1 / CV_8UC3 (copied); ValueError for other shapes or types.
cv::Mat color_image(const py::array& a);
/// HxW float32 (m) or uint16 (raw) -> CV_32FC1 / CV_16UC1 (copied).
cv::Mat depth_image(const py::array& a);
/// A cv::Mat (8UC1, 8UC3, 32FC1, 16UC1) as a new numpy array.
py::array image_array(const cv::Mat& m);
/// Poses as rows [t_s, px, py, pz, qx, qy, qz, qw] (N, 8): the TUM columns.
py::array_t<double> pose_rows(const std::vector<PoseRow>& poses);
py::array_t<double> trajectory_rows(const Trajectory& t);
/// (N, 8) TUM rows -> Trajectory; ValueError unless 8 columns and increasing stamps.
Trajectory rows_trajectory(const py::array_t<double, py::array::c_style | py::array::forcecast>& rows);
/// "camera" | "imu".
PoseFrame pose_frame(const std::string& name);

}  // namespace pgdvio::python
