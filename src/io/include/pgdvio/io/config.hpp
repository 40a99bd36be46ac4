#pragma once
// The configuration file: dataset reading, sensor calibration overrides, bag topics, and the
// estimator's section, which is kept as raw YAML for the estimator's own options to bind
// (load_estimator_options). Schema: docs/config.md.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "pgdvio/core/sensor_data.hpp"
#include "pgdvio/io/bag_options.hpp"
#include "pgdvio/io/options_yaml.hpp"

namespace pgdvio {

/// "Not set: keep the dataset's value" for the numeric calibration overrides.
inline constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
inline bool is_set(double v) { return !std::isnan(v); }

/// Camera intrinsics overrides; unset fields keep the dataset's calibration. Distortion models
/// and their coefficients: pgdvio/core/camera.hpp and docs/config.md.
struct CameraOverrides {
  int width = 0;         ///< image width, pixels (0 = from the dataset)
  int height = 0;        ///< image height, pixels (0 = from the dataset)
  double fx = kUnset;    ///< focal length x, pixels
  double fy = kUnset;    ///< focal length y, pixels
  double cx = kUnset;    ///< principal point x, pixels
  double cy = kUnset;    ///< principal point y, pixels
  /// "" = the dataset's; radtan (plumb_bob, radial-tangential) or equidistant (fisheye,
  /// kannala_brandt). A model other than the dataset's starts from zero coefficients.
  std::string distortion_model;
  double k1 = kUnset;    ///< radial coefficient (radtan r², equidistant θ³), unitless
  double k2 = kUnset;    ///< radial coefficient (radtan r⁴, equidistant θ⁵), unitless
  double p1 = kUnset;    ///< tangential coefficient (radtan only), unitless
  double p2 = kUnset;    ///< tangential coefficient (radtan only), unitless
  double k3 = kUnset;    ///< radial coefficient (radtan r⁶, equidistant θ⁷), unitless
  double k4 = kUnset;    ///< radial coefficient (equidistant θ⁹ only), unitless

  template <class V>
  void visit(V& v) {
    v("width", width, "image width, pixels (0 = from the dataset)");
    v("height", height, "image height, pixels (0 = from the dataset)");
    v("fx", fx, "focal length x, pixels");
    v("fy", fy, "focal length y, pixels");
    v("cx", cx, "principal point x, pixels");
    v("cy", cy, "principal point y, pixels");
    v("distortion_model", distortion_model,
      "distortion model: radtan (plumb_bob, radial-tangential) or equidistant (fisheye, "
      "kannala_brandt); empty = from the dataset");
    v("k1", k1, "radial distortion k1 (radtan r^2, equidistant theta^3)");
    v("k2", k2, "radial distortion k2 (radtan r^4, equidistant theta^5)");
    v("p1", p1, "tangential distortion p1 (radtan only)");
    v("p2", p2, "tangential distortion p2 (radtan only)");
    v("k3", k3, "radial distortion k3 (radtan r^6, equidistant theta^7)");
    v("k4", k4, "radial distortion k4 (equidistant theta^9 only)");
  }
};

/// IMU noise overrides (continuous-time densities); unset fields keep the dataset's values.
struct ImuNoiseOverrides {
  double gyro_noise = kUnset;   ///< gyroscope white noise, rad/s/√Hz
  double gyro_walk = kUnset;    ///< gyroscope bias random walk, rad/s²/√Hz
  double accel_noise = kUnset;  ///< accelerometer white noise, m/s²/√Hz
  double accel_walk = kUnset;   ///< accelerometer bias random walk, m/s³/√Hz
  double rate_hz = kUnset;      ///< nominal sample rate, Hz

  template <class V>
  void visit(V& v) {
    v("gyro_noise", gyro_noise, "gyroscope white noise density, rad/s/sqrt(Hz)");
    v("gyro_walk", gyro_walk, "gyroscope bias random walk, rad/s^2/sqrt(Hz)");
    v("accel_noise", accel_noise, "accelerometer white noise density, m/s^2/sqrt(Hz)");
    v("accel_walk", accel_walk, "accelerometer bias random walk, m/s^3/sqrt(Hz)");
    v("rate_hz", rate_hz, "nominal IMU sample rate, Hz");
  }
};

/// The `sensors:` section: where calibration comes from and what to override.
struct SensorOverrides {
  /// Calibration file replacing the dataset's own (CID-SIMS, VCU-RVI or ORB-SLAM/TUM yaml);
  /// a relative path is relative to the config file.
  std::string calibration;
  CameraOverrides camera;
  /// IMU -> camera transform, 16 numbers row-major (maps points from {I} to {C}); empty = keep.
  std::vector<double> T_ItoC;
  /// Camera -> IMU transform (VCU-RVI's body_T_cam0), 16 numbers row-major; empty = keep.
  std::vector<double> T_CtoI;
  double time_offset = kUnset;  ///< s, t_imu = t_cam + time_offset
  ImuNoiseOverrides imu;
  double gravity = kUnset;      ///< magnitude of gravity, m/s²

  template <class V>
  void visit(V& v) {
    v("calibration", calibration,
      "calibration file (CID-SIMS, VCU-RVI or ORB-SLAM yaml) replacing the dataset's own; "
      "relative to the config file");
    v.section("camera", camera);
    v("T_ItoC", T_ItoC, "IMU->camera transform, 16 numbers row-major (empty = from the dataset)");
    v("T_CtoI", T_CtoI, "camera->IMU transform, 16 numbers row-major (empty = from the dataset)");
    v("time_offset", time_offset, "camera-IMU time offset, s: t_imu = t_cam + time_offset");
    v.section("imu", imu);
    v("gravity", gravity, "magnitude of gravity, m/s^2");
  }
};

/// The `dataset:` section: how folders are read.
struct DatasetOptions {
  /// Reader: "auto" (detect), "cid_sims", "tum", "bag" (ROS1), "realsense" (RealSense SDK .bag)
  /// or "ros2" (.db3, .mcap, or a rosbag2 folder).
  std::string format = "auto";
  /// Raw depth units per metre; unset = the dataset's (CID-SIMS depth_factor, else 1000; TUM 5000;
  /// RealSense the file's Depth Units; 16-bit depth in ROS bags 1000).
  double depth_scale = kUnset;
  double max_pair_dt = 0.02;  ///< s, TUM folders: largest colour-depth stamp difference of a pair

  template <class V>
  void visit(V& v) {
    v("format", format, "dataset reader: auto, cid_sims, tum, bag, realsense or ros2");
    v("depth_scale", depth_scale,
      "raw depth units per metre (unset: CID-SIMS calibration depth_factor or 1000, TUM 5000)");
    v("max_pair_dt", max_pair_dt, "TUM folders: largest colour/depth stamp difference in a pair, s");
  }
};

/// A whole configuration file.
struct Config {
  DatasetOptions dataset;
  SensorOverrides sensors;
  BagOptions bag;
  /// The `estimator:` section as written (null when absent); bind it with load_estimator_options.
  YAML::Node estimator;
  /// The file this was loaded from ("" for the built-in defaults); messages and relative paths.
  std::string file;

  /// Visits the sections bound here (not `estimator`, which the estimator binds itself).
  template <class V>
  void visit(V& v) {
    v.section("dataset", dataset);
    v.section("sensors", sensors);
    v.section("bag", bag);
  }
};

/// Reads a config file. Unknown keys anywhere outside `estimator:` are InputErrors; so is a
/// missing file or a YAML syntax error (with its line).
Config load_config(const std::string& file);

/// The configuration as YAML that load_config reads back to the same values (unset numbers as
/// .nan), each key with its documentation as a comment; for writing next to a run's output.
std::string config_to_yaml(const Config& config);

/// Binds the raw `estimator:` section to the estimator's options (unknown keys rejected with
/// paths "estimator.<key>" and the config file's line). Absent section: defaults stay.
template <class Options>
void load_estimator_options(const Config& config, Options& opts) {
  load_options(config.estimator, opts, config.file.empty() ? "<config>" : config.file,
               "estimator");
}

/// Applies the `sensors:` overrides to a calibration (the dataset's own or a default one).
/// Throws InputError for an override that cannot be used (a transform that is not 16 numbers
/// or not rigid, both T_ItoC and T_CtoI given, non-positive focal length).
void apply_sensor_overrides(const SensorOverrides& sensors, const std::string& config_file,
                            SensorCalibration& calib);

}  // namespace pgdvio
