// pgdvio.Calibration and pgdvio.Odometry: the streaming interface (pgdvio/odometry.hpp) fed
// with numpy arrays.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "pgdvio/odometry.hpp"

namespace pgdvio::python {
namespace {

void bind_calibration(py::module_& m) {
  py::class_<SensorCalibration>(m, "Calibration",
                                "Camera intrinsics, camera-IMU extrinsics and time offset, IMU noise "
                                "(docs/conventions.md for frames and signs)")
      .def(py::init<>())
      .def_property("width", [](const SensorCalibration& c) { return c.camera.width; },
                    [](SensorCalibration& c, int v) { c.camera.width = v; }, "image width, pixels")
      .def_property("height", [](const SensorCalibration& c) { return c.camera.height; },
                    [](SensorCalibration& c, int v) { c.camera.height = v; }, "image height, pixels")
      .def_property("intrinsics",
                    [](const SensorCalibration& c) {
                      return std::vector<double>{c.camera.fx, c.camera.fy, c.camera.cx, c.camera.cy};
                    },
                    [](SensorCalibration& c, const std::vector<double>& v) {
                      if (v.size() != 4) throw py::value_error("intrinsics: [fx, fy, cx, cy], pixels");
                      c.camera.fx = v[0], c.camera.fy = v[1], c.camera.cx = v[2], c.camera.cy = v[3];
                    },
                    "[fx, fy, cx, cy], pixels")
      .def_property("distortion_model",
                    [](const SensorCalibration& c) { return std::string(distortion_model_name(c.camera.distortion)); },
                    [](SensorCalibration& c, const std::string& name) {
                      const auto model = parse_distortion_model(name);
                      if (!model) throw py::value_error(std::string("distortion model: one of ") + kDistortionModelNames);
                      c.camera.distortion = *model;
                    },
                    "radtan or equidistant")
      .def_property("distortion",
                    [](const SensorCalibration& c) {
                      return std::vector<double>{c.camera.k1, c.camera.k2, c.camera.p1, c.camera.p2, c.camera.k3,
                                                 c.camera.k4};
                    },
                    [](SensorCalibration& c, const std::vector<double>& v) {
                      if (v.size() != 6) throw py::value_error("distortion: [k1, k2, p1, p2, k3, k4]");
                      c.camera.k1 = v[0], c.camera.k2 = v[1], c.camera.p1 = v[2], c.camera.p2 = v[3];
                      c.camera.k3 = v[4], c.camera.k4 = v[5];
                    },
                    "[k1, k2, p1, p2, k3, k4] (OpenCV order; p1 p2 radtan only, k4 equidistant only)")
      .def_readwrite("R_ItoC", &SensorCalibration::R_ItoC, "rotation {I} -> {C}, 3x3")
      .def_readwrite("p_IinC", &SensorCalibration::p_IinC, "{I}'s origin in {C}, m")
      .def_property("time_offset", [](const SensorCalibration& c) { return ns_to_seconds(c.time_offset); },
                    [](SensorCalibration& c, double s) { c.time_offset = seconds_to_ns(s); },
                    "s, t_imu = t_cam + time_offset")
      .def_property("imu_noise",
                    [](const SensorCalibration& c) {
                      return std::vector<double>{c.imu.gyro_noise, c.imu.gyro_walk, c.imu.accel_noise,
                                                 c.imu.accel_walk, c.imu.rate_hz};
                    },
                    [](SensorCalibration& c, const std::vector<double>& v) {
                      if (v.size() != 5)
                        throw py::value_error("imu_noise: [gyro_noise, gyro_walk, accel_noise, accel_walk, rate_hz]");
                      c.imu = {v[0], v[1], v[2], v[3], v[4]};
                    },
                    "[gyro_noise rad/s/sqrt(Hz), gyro_walk rad/s^2/sqrt(Hz), accel_noise m/s^2/sqrt(Hz), "
                    "accel_walk m/s^3/sqrt(Hz), rate_hz]")
      .def_readwrite("gravity", &SensorCalibration::gravity, "magnitude of gravity, m/s^2");
}

/// Odometry with the frame its poses are reported in.
struct PyOdometry {
  std::unique_ptr<Odometry> odo;
  PoseFrame frame;

  py::array_t<double> rows(const std::vector<PoseEstimate>& poses) const {
    std::vector<PoseRow> r;
    r.reserve(poses.size());
    for (const PoseEstimate& p : poses) r.push_back(pose_row(p, frame));
    return pose_rows(r);
  }
};

py::object imu_state_dict(const std::optional<ImuState>& x) {
  if (!x) return py::none();
  const Eigen::Quaterniond q(x->R_ItoG());
  py::dict d;
  d["t"] = ns_to_seconds(x->t);
  d["p_IinG"] = Eigen::Vector3d(x->p_IinG);
  d["q_ItoG_xyzw"] = Eigen::Vector4d(q.x(), q.y(), q.z(), q.w());
  d["v_IinG"] = Eigen::Vector3d(x->v_IinG);
  d["bg"] = Eigen::Vector3d(x->bg);
  d["ba"] = Eigen::Vector3d(x->ba);
  return d;
}

}  // namespace

py::dict stats_dict(const EstimatorStats& s) {
  py::dict d;
  d["frames"] = s.frames;
  d["frames_processed"] = s.frames_processed;
  d["frames_before_init"] = s.frames_before_init;
  d["imu_samples"] = s.imu_samples;
  d["msckf_features"] = s.points_msckf;
  d["slam_points_added"] = s.points_slam;
  d["updates_rejected"] = s.updates_rejected;
  d["planes_extracted"] = s.planes_extracted;
  d["plane_updates"] = s.plane_updates;
  d["planes_added"] = s.planes_added;
  d["planes_merged"] = s.planes_merged;
  d["warnings"] = s.warnings;
  return d;
}

py::dict health_dict(const HealthStats& h, const EstimatorStats& s) {
  py::dict d;
  d["frames_with_visual_update"] = h.frames_with_visual_update;
  d["visual_update_share"] =
      s.frames_processed > 0 ? double(h.frames_with_visual_update) / double(s.frames_processed) : 0.0;
  d["imu_only_stretches"] = h.imu_only_stretches;
  d["imu_only_longest_s"] = h.imu_only_longest_s;
  d["imu_only_total_s"] = h.imu_only_total_s;
  d["chi2_per_dof_accepted_p50"] = h.chi2_accepted.quantile(0.5);
  d["chi2_per_dof_rejected_count"] = h.chi2_rejected.count();
  return d;
}

py::list plane_map_list(const std::vector<MapPlane>& planes) {
  py::list out;
  for (const MapPlane& p : planes) {
    py::dict d;
    d["id"] = p.id;
    d["n"] = Eigen::Vector3d(p.n);
    d["d"] = p.d;
    d["cov_Pi"] = Eigen::Matrix3d(p.cov_Pi);
    d["area"] = p.area;
    d["observations"] = p.observations;
    d["in_state"] = p.in_state;
    d["merged_into"] = p.merged_into;
    Eigen::MatrixX3d outline(static_cast<Eigen::Index>(p.outline.size()), 3);
    for (std::size_t i = 0; i < p.outline.size(); ++i) outline.row(static_cast<Eigen::Index>(i)) = p.outline[i];
    d["outline"] = outline;
    out.append(d);
  }
  return out;
}

void bind_odometry(py::module_& m) {
  bind_calibration(m);
  py::class_<PyOdometry>(m, "Odometry",
                         "The streaming estimator (pgdvio/odometry.hpp): feed IMU rows and RGB-D frames in time "
                         "order, get poses back as rows [t, px, py, pz, qx, qy, qz, qw] (TUM columns)")
      .def(py::init([](const SensorCalibration& calib, const std::string& mode, const std::string& config_yaml,
                       double depth_scale, const std::string& frame) {
             OdometryOptions o{mode, config_yaml, depth_scale};
             return PyOdometry{std::make_unique<Odometry>(calib, o), pose_frame(frame)};
           }),
           py::arg("calibration"), py::arg("mode") = "", py::arg("config_yaml") = "", py::arg("depth_scale") = 1000.0,
           py::arg("frame") = "camera",
           "mode: points | mono | planes | full ('' = the YAML's, else points); config_yaml: a config file's "
           "text or its estimator: mapping; depth_scale: raw units per metre of uint16 depth; frame: 'camera' "
           "or 'imu', the body whose poses are returned")
      .def("add_imu",
           [](PyOdometry& self, const py::array_t<double, py::array::c_style | py::array::forcecast>& rows) {
             std::vector<PoseEstimate> poses;
             for (const ImuSample& s : imu_rows(rows))
               for (PoseEstimate& p : self.odo->add_imu(s)) poses.push_back(p);
             return self.rows(poses);
           },
           py::arg("rows"), "IMU rows [t_s, gx, gy, gz (rad/s), ax, ay, az (m/s^2)], shape (7,) or (N, 7); returns "
           "the poses of frames that became ready, shape (M, 8)")
      .def("add_frame",
           [](PyOdometry& self, double t, const py::array& color, const py::array& depth) {
             RgbdFrame f;
             f.t = seconds_to_ns(t);
             f.color = color_image(color);
             f.depth = depth_image(depth);
             return self.rows(self.odo->add_frame(f));
           },
           py::arg("t"), py::arg("color"), py::arg("depth"),
           "t: s, camera clock; color: uint8 (H, W, 3) BGR or (H, W); depth: float32 metres or uint16, (H, W), "
           "0 = none. Returns the poses that became ready, shape (M, 8)")
      .def_property_readonly("initialized", [](const PyOdometry& s) { return s.odo->initialized(); })
      .def_property_readonly("init_status", [](const PyOdometry& s) { return s.odo->init_status(); },
                             "why the filter has not started yet ('' once it has)")
      .def_property_readonly("mode", [](const PyOdometry& s) { return s.odo->options().mode; })
      .def("latest_imu_state", [](const PyOdometry& s) { return imu_state_dict(s.odo->latest_imu_state()); },
           "the newest IMU state propagated past the last frame (dict), None before initialization")
      .def("plane_map", [](const PyOdometry& s) { return plane_map_list(s.odo->plane_map()); },
           "every plane landmark so far: dicts with n, d (n.x = d in {G}), cov_Pi, area, outline, ...")
      .def("stats", [](const PyOdometry& s) { return stats_dict(s.odo->stats()); })
      .def("health", [](const PyOdometry& s) { return health_dict(s.odo->health(), s.odo->stats()); },
           "visual-update share, IMU-only stretches, chi2 of the point updates (summary.json health)");
}

}  // namespace pgdvio::python
