#include "pgdvio/io/config.hpp"

#include "pgdvio/core/error.hpp"
#include "pgdvio/io/calibration.hpp"

namespace pgdvio {
namespace {

void set_if(double value, double& target) {
  if (is_set(value)) target = value;
}

// The model first: coefficients of another model mean nothing in this one, so a change of model
// starts from zero coefficients; then the coefficients that belong to the model.
void apply_distortion(const CameraOverrides& o, const std::string& file, CameraModel& cam) {
  if (!o.distortion_model.empty()) {
    const std::optional<DistortionModel> m = parse_distortion_model(o.distortion_model);
    if (!m) {
      throw InputError(file, 0, std::string("sensors.camera.distortion_model: expected ") + kDistortionModelNames +
                                    ", got '" + o.distortion_model + "'");
    }
    if (*m != cam.distortion) cam.k1 = cam.k2 = cam.p1 = cam.p2 = cam.k3 = cam.k4 = 0.0;
    cam.distortion = *m;
  }
  const bool fisheye = cam.distortion == DistortionModel::kEquidistant;
  if (fisheye && (is_set(o.p1) || is_set(o.p2))) {
    throw InputError(file, 0, "sensors.camera: p1, p2 belong to radtan, not the equidistant model");
  }
  if (!fisheye && is_set(o.k4)) {
    throw InputError(file, 0, "sensors.camera: k4 belongs to the equidistant model, not radtan");
  }
  set_if(o.k1, cam.k1);
  set_if(o.k2, cam.k2);
  set_if(o.p1, cam.p1);
  set_if(o.p2, cam.p2);
  set_if(o.k3, cam.k3);
  set_if(o.k4, cam.k4);
}

void apply_camera(const CameraOverrides& o, const std::string& file, CameraModel& cam) {
  if (o.width < 0 || o.height < 0 || o.width > kMaxImageSide || o.height > kMaxImageSide)
    throw InputError(file, 0, "sensors.camera: image size outside 1.." + std::to_string(kMaxImageSide) + " pixels");
  if (o.width > 0) cam.width = o.width;
  if (o.height > 0) cam.height = o.height;
  set_if(o.fx, cam.fx);
  set_if(o.fy, cam.fy);
  set_if(o.cx, cam.cx);
  set_if(o.cy, cam.cy);
  apply_distortion(o, file, cam);
  if (!(cam.fx > 0 && cam.fy > 0)) {
    throw InputError(file, 0, "sensors.camera: focal length must be positive (fx, fy)");
  }
  check_distortion_invertible(cam, file, "sensors.camera: the distortion");
}

void apply_extrinsics(const SensorOverrides& s, const std::string& file, SensorCalibration& c) {
  if (!s.T_ItoC.empty() && !s.T_CtoI.empty()) {
    throw InputError(file, 0, "sensors: give T_ItoC or T_CtoI, not both");
  }
  const bool inverse = !s.T_CtoI.empty();
  const std::vector<double>& m = inverse ? s.T_CtoI : s.T_ItoC;
  if (m.empty()) return;
  const std::string key = inverse ? "sensors.T_CtoI" : "sensors.T_ItoC";
  if (m.size() != 16) {
    throw InputError(file, 0, key + ": expected 16 numbers (4x4 row-major), got " +
                                  std::to_string(m.size()));
  }
  Eigen::Matrix3d R;
  Eigen::Vector3d p;
  rigid_from_row_major(m.data(), file, key, R, p);
  c.R_ItoC = inverse ? Eigen::Matrix3d(R.transpose()) : R;
  c.p_IinC = inverse ? Eigen::Vector3d(-R.transpose() * p) : p;
}

}  // namespace

Config load_config(const std::string& file) {
  const YAML::Node root = load_yaml_file(file);
  Config config;
  config.file = file;
  YamlOptionLoader loader(root, file, "");
  config.visit(loader);
  loader.allow("estimator");
  loader.finish();
  if (root.IsMap() && root["estimator"]) {
    config.estimator = root["estimator"];
    require_yaml_map(config.estimator, file, "estimator.");
  }
  const std::string& fmt = config.dataset.format;
  if (fmt != "auto" && fmt != "cid_sims" && fmt != "tum" && fmt != "bag" && fmt != "realsense" &&
      fmt != "ros2") {
    throw InputError(file, yaml_line(root["dataset"]["format"]),
                     "dataset.format: expected auto, cid_sims, tum, bag, realsense or ros2, got '" +
                         fmt + "'");
  }
  if (!(config.dataset.max_pair_dt >= 0)) {
    throw InputError(file, yaml_line(root["dataset"]["max_pair_dt"]),
                     "dataset.max_pair_dt: must be >= 0 s");
  }
  if (is_set(config.dataset.depth_scale) && !(config.dataset.depth_scale > 0)) {
    throw InputError(file, yaml_line(root["dataset"]["depth_scale"]),
                     "dataset.depth_scale: must be > 0 (raw units per metre)");
  }
  return config;
}

std::string config_to_yaml(const Config& config) {
  Config copy = config;
  OptionYamlWriter writer;
  copy.visit(writer);
  std::string out = writer.text();
  if (config.estimator && !config.estimator.IsNull() && config.estimator.size() > 0) {
    YAML::Node wrapped;
    wrapped["estimator"] = config.estimator;
    YAML::Emitter emit;
    emit << wrapped;
    out += std::string(emit.c_str()) + "\n";
  }
  return out;
}

void apply_sensor_overrides(const SensorOverrides& s, const std::string& config_file,
                            SensorCalibration& c) {
  const std::string file = config_file.empty() ? "<config>" : config_file;
  apply_camera(s.camera, file, c.camera);
  apply_extrinsics(s, file, c);
  if (is_set(s.time_offset)) {
    if (!(std::abs(s.time_offset) <= kMaxTimeOffset))
      throw InputError(file, 0, "sensors.time_offset: must be within ±" + std::to_string(kMaxTimeOffset) + " s");
    c.time_offset = seconds_to_ns(s.time_offset);
  }
  set_if(s.imu.gyro_noise, c.imu.gyro_noise);
  set_if(s.imu.gyro_walk, c.imu.gyro_walk);
  set_if(s.imu.accel_noise, c.imu.accel_noise);
  set_if(s.imu.accel_walk, c.imu.accel_walk);
  set_if(s.imu.rate_hz, c.imu.rate_hz);
  set_if(s.gravity, c.gravity);
}

}  // namespace pgdvio
