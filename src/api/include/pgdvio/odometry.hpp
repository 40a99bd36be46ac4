#pragma once
// pgdvio's streaming interface: feed IMU samples and RGB-D frames as they arrive, get the poses,
// the plane map and the filter's health back. No file I/O: data and options come in as values
// (a config's `estimator:` section as YAML text), messages go to an injected Logger. Two
// Odometry objects can run side by side in one process. docs/api.md shows it in use.
//
//   pgdvio::Odometry odo(calibration, {.mode = "planes"});
//   odo.add_imu({t_ns, gyro, accel});                          // rad/s, m/s², {I}
//   for (const pgdvio::PoseEstimate& p : odo.add_frame(frame))   // colour + depth (m)
//     use(p.t, p.R_GtoC.transpose(), p.p_CinG);
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pgdvio/core/dataset_source.hpp"
#include "pgdvio/core/logger.hpp"
#include "pgdvio/core/plane_map.hpp"
#include "pgdvio/core/sensor_data.hpp"
#include "pgdvio/estimator/estimator.hpp"
#include "pgdvio/estimator/estimator_options.hpp"

namespace pgdvio {

/// What an Odometry is built from, besides the calibration.
struct OdometryOptions {
  /// points | mono | planes | full (docs/config.md, `estimator.mode`); "" = the YAML's, else points.
  std::string mode{};
  /// A config file's text (docs/config.md) or just its `estimator:` mapping; only the estimator
  /// options are read from it, unknown keys are errors. "" = the defaults.
  std::string config_yaml{};
  /// Raw units per metre of 16-bit depth images given to add_frame (32-bit float depth is metres).
  double depth_scale = 1000.0;
};

/// The estimator options an OdometryOptions stands for: the YAML's `estimator:` section over the
/// defaults, then `mode`; checked as `pgdvio run` checks them. Throws InputError naming the key.
EstimatorOptions make_estimator_options(const OdometryOptions& options);

/// Throws InputError ("estimator.KEY: reason") for options the estimator cannot run with: every
/// check of check_estimator_options (pgdvio/estimator/options_check.hpp), which the estimator
/// itself leaves to its asserts.
void validate_estimator_options(const EstimatorOptions& options);

/// Which body a pose is given for: the camera {C} (TUM / CID-SIMS ground truth) or the IMU {I}.
enum class PoseFrame { kCamera, kImu };

/// Which clock a pose is stamped on: the frame's (camera) stamp t, or the IMU clock's t + t_d,
/// the time the filter's pose belongs to (PoseEstimate::t_imu). Ground truth on the camera's
/// clock (TUM folders, the simulator's groundtruth.txt) wants kCamera; ground truth on the IMU's
/// clock (an IMU made from the ground truth by `pgdvio simulate-imu`) wants kImu.
enum class PoseClock { kCamera, kImu };

/// A pose as a trajectory file row: t (ns, on the chosen clock), p_BinW (m), q_BtoW (Hamilton, unit).
struct PoseRow {
  Timestamp t = 0;
  Eigen::Vector3d p_BinW = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_BtoW = Eigen::Quaterniond::Identity();
};
PoseRow pose_row(const PoseEstimate& pose, PoseFrame frame, PoseClock clock = PoseClock::kCamera);

class Odometry {
 public:
  /// `logger` (not owned) receives the estimator's messages; nullptr drops them.
  Odometry(const SensorCalibration& calibration, const OdometryOptions& options = {},
           Logger* logger = nullptr);
  /// With options set in code (validated like make_estimator_options' result).
  Odometry(const SensorCalibration& calibration, const EstimatorOptions& options, double depth_scale = 1000.0,
           Logger* logger = nullptr);
  ~Odometry();
  Odometry(const Odometry&) = delete;
  Odometry& operator=(const Odometry&) = delete;

  /// One IMU reading (IMU clock). Returns the poses of frames that this reading made ready: a
  /// frame waits until the IMU covers its time plus the camera-IMU offset. Throws InputError for
  /// a NaN or infinite reading (the filter is left untouched); a stamp that does not increase is
  /// dropped and counted (stats().imu_out_of_order).
  std::vector<PoseEstimate> add_imu(const ImuSample& sample);
  /// One RGB-D frame (camera clock). Colour CV_8UC3 (BGR) or CV_8UC1; depth CV_32FC1 in metres
  /// or CV_16UC1 in 1/depth_scale m, 0 = none, the colour's size. The images are shared, not
  /// copied: do not write into them afterwards. Throws InputError for images of another type
  /// or size than the calibration's camera (bad data is not left to an assert).
  std::vector<PoseEstimate> add_frame(const RgbdFrame& frame);
  /// Either of the above (a DatasetSource's events).
  std::vector<PoseEstimate> add(const SensorEvent& event);

  bool initialized() const;
  /// Why the filter has not started yet ("" once it has).
  std::string init_status() const;
  /// The newest pose, propagated with the IMU (mean only) past the last frame; nullopt before
  /// initialization.
  std::optional<ImuState> latest_imu_state() const;
  /// Every plane landmark so far, marginalized ones included (empty unless planes/full mode).
  std::vector<MapPlane> plane_map() const;
  const EstimatorStats& stats() const;
  const HealthStats& health() const;
  const EstimatorOptions& options() const;
  const SensorCalibration& calibration() const;
  /// The estimator itself, for what this interface does not wrap (state, timings, drift log).
  const Estimator& estimator() const { return *estimator_; }

 private:
  RgbdFrame checked(const RgbdFrame& frame) const;

  SensorCalibration calibration_;
  double depth_scale_;
  std::unique_ptr<Estimator> estimator_;
};

}  // namespace pgdvio
