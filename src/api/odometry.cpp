// The streaming interface over the Estimator: options from YAML text, input checks that turn bad
// arrays into InputError instead of asserts, 16-bit depth scaled to metres.
#include "pgdvio/odometry.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <string>

#include "pgdvio/core/error.hpp"
#include "pgdvio/estimator/options_check.hpp"
#include "pgdvio/io/options_yaml.hpp"

namespace pgdvio {
namespace {

constexpr const char* kYamlName = "<config_yaml>";

/// The `estimator:` mapping of a config file's text, or the text itself when it is one: a
/// mapping with any of the config file's top-level sections is a whole config.
YAML::Node estimator_section(const std::string& text) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(kYamlName, e.mark.is_null() ? 0 : e.mark.line + 1, "YAML syntax: " + e.msg);
  }
  if (!root.IsMap()) return root;
  for (const char* top : {"dataset", "sensors", "bag", "estimator"})
    if (root[top]) return root["estimator"];
  return root;
}

}  // namespace

void validate_estimator_options(const EstimatorOptions& o) { check_estimator_options(o); }

EstimatorOptions make_estimator_options(const OdometryOptions& options) {
  EstimatorOptions opts;
  if (!options.config_yaml.empty()) load_options(estimator_section(options.config_yaml), opts, kYamlName, "estimator");
  if (!options.mode.empty()) opts.mode = options.mode;
  validate_estimator_options(opts);
  return opts;
}

PoseRow pose_row(const PoseEstimate& p, PoseFrame frame, PoseClock clock) {
  const bool imu = frame == PoseFrame::kImu;
  const Mat3 R_BtoW = imu ? p.R_GtoI.transpose() : p.R_GtoC.transpose();
  return {clock == PoseClock::kImu ? p.t_imu : p.t, imu ? p.p_IinG : p.p_CinG,
          Eigen::Quaterniond(R_BtoW).normalized()};
}

Odometry::Odometry(const SensorCalibration& calibration, const OdometryOptions& options, Logger* logger)
    : Odometry(calibration, make_estimator_options(options), options.depth_scale, logger) {}

Odometry::Odometry(const SensorCalibration& calibration, const EstimatorOptions& options, double depth_scale,
                   Logger* logger)
    : calibration_(calibration), depth_scale_(depth_scale) {
  validate_estimator_options(options);
  if (!(depth_scale > 0)) throw InputError("depth_scale must be > 0 (raw units per metre)");
  const CameraModel& cam = calibration.camera;
  if (cam.width <= 0 || cam.height <= 0 || !(cam.fx > 0) || !(cam.fy > 0))
    throw InputError("calibration: the camera needs a positive size and focal lengths");
  estimator_ = std::make_unique<Estimator>(options, calibration_, logger);
}

Odometry::~Odometry() = default;

RgbdFrame Odometry::checked(const RgbdFrame& frame) const {
  const CameraModel& cam = calibration_.camera;
  const auto where = [&] { return frame.source.empty() ? std::string("frame at t = ") + seconds_text(frame.t) : frame.source; };
  if (frame.color.empty() || (frame.color.type() != CV_8UC3 && frame.color.type() != CV_8UC1))
    throw InputError(where() + ": colour must be 8-bit with 1 or 3 channels");
  if (frame.color.cols != cam.width || frame.color.rows != cam.height)
    throw InputError(where() + ": colour is " + std::to_string(frame.color.cols) + "x" +
                     std::to_string(frame.color.rows) + ", the calibration's camera " + std::to_string(cam.width) +
                     "x" + std::to_string(cam.height));
  if (frame.depth.empty() || frame.depth.size() != frame.color.size())
    throw InputError(where() + ": depth must have the colour's size");
  RgbdFrame out = frame;
  if (frame.depth.type() == CV_16UC1)
    frame.depth.convertTo(out.depth, CV_32FC1, 1.0 / depth_scale_);
  else if (frame.depth.type() != CV_32FC1)
    throw InputError(where() + ": depth must be 32-bit float (m) or 16-bit (1/depth_scale m)");
  return out;
}

std::vector<PoseEstimate> Odometry::add_imu(const ImuSample& sample) {
  // A NaN reading would spread through the state's covariance at the next propagation; `run`
  // drops such samples with a counted warning (io's CheckedSource), the library refuses them.
  if (!sample.gyro.allFinite() || !sample.accel.allFinite())
    throw InputError("IMU sample at t = " + seconds_text(sample.t) + ": a reading is NaN or infinite");
  return estimator_->process(sample);
}

std::vector<PoseEstimate> Odometry::add_frame(const RgbdFrame& frame) { return estimator_->process(checked(frame)); }

std::vector<PoseEstimate> Odometry::add(const SensorEvent& event) {
  if (const auto* f = std::get_if<RgbdFrame>(&event)) return add_frame(*f);
  return add_imu(std::get<ImuSample>(event));
}

bool Odometry::initialized() const { return estimator_->initialized(); }
std::string Odometry::init_status() const { return estimator_->init_status(); }
std::optional<ImuState> Odometry::latest_imu_state() const { return estimator_->fast_pose(); }
std::vector<MapPlane> Odometry::plane_map() const { return estimator_->plane_map(); }
const EstimatorStats& Odometry::stats() const { return estimator_->stats(); }
const HealthStats& Odometry::health() const { return estimator_->health(); }
const EstimatorOptions& Odometry::options() const { return estimator_->options(); }
const SensorCalibration& Odometry::calibration() const { return calibration_; }

}  // namespace pgdvio
