#pragma once
// One simulated sequence: scene, ground-truth trajectory, sensor calibration (true and as
// written), IMU readings with noise and bias random walk, and the frame timeline.
//
// Frames and clocks (docs/conventions.md):
//  - {G} is the scene frame shifted so the camera starts at the origin: gravity-aligned, z up,
//    gravity (0, 0, −g), and no plane passes through the origin.
//  - The IMU clock is the true clock. A frame captured at IMU time t_capture carries the camera
//    stamp t = t_capture − time_offset (t_imu = t_cam + time_offset, CID-SIMS timeshift_CtoI).
#include <cstdint>
#include <random>
#include <vector>

#include "pgdvio/core/sensor_data.hpp"
#include "pgdvio/sim/geometry.hpp"
#include "pgdvio/sim/imu_axes.hpp"
#include "pgdvio/sim/scene.hpp"
#include "pgdvio/sim/trajectory.hpp"

namespace pgdvio::sim {

/// Command-line style overrides of a scene's settings (0 / negative = keep the scene's).
struct SimulationOverrides {
  std::int64_t seed = -1;   ///< replaces the scene's seed when >= 0
  double duration = -1.0;   ///< seconds of data to produce when > 0 (the trajectory is held still after its end)
  int width = 0;            ///< image width, pixels, when > 0 (intrinsics scale)
  int height = 0;           ///< image height, pixels, when > 0 (intrinsics scale)
};

/// True IMU state at one IMU sample (what imu_state_gt.txt holds).
struct ImuStateGt {
  Timestamp t = 0;  ///< IMU clock
  Eigen::Matrix3d R_ItoG = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_IinG = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_IinG = Eigen::Vector3d::Zero();
  Eigen::Vector3d bg = Eigen::Vector3d::Zero();  ///< gyroscope bias, rad/s
  Eigen::Vector3d ba = Eigen::Vector3d::Zero();  ///< accelerometer bias, m/s²
};

/// The CID-SIMS rig: intrinsics scaled to width x height, T_ItoC, time offset, IMU noise.
SensorCalibration cid_sims_calibration(const SensorOptions& sensors);

/// A 64-bit seed for one named random stream of a simulation (streams are independent).
std::uint64_t stream_seed(std::uint64_t seed, const char* stream);

class Simulation {
 public:
  explicit Simulation(Scene scene, const SimulationOverrides& overrides = {});

  const Scene& scene() const { return scene_; }
  std::uint64_t seed() const { return scene_.seed; }
  const SceneGeometry& geometry() const { return geometry_; }
  const Trajectory& trajectory() const { return trajectory_; }
  /// Scene coordinates − origin_shift() = {G} coordinates.
  const Eigen::Vector3d& origin_shift() const { return shift_; }

  /// The sensors as they really are.
  const SensorCalibration& true_calibration() const { return true_calib_; }
  /// The calibration written to calibration.yaml (perturbed when the scene asks for it).
  const SensorCalibration& written_calibration() const { return written_calib_; }

  /// IMU readings (noisy unless sensors.imu.noise is false), IMU clock, time-ordered.
  const std::vector<ImuSample>& imu() const { return imu_; }
  /// The true state at every IMU sample.
  const std::vector<ImuStateGt>& imu_states() const { return states_; }
  /// The IMU's true scale and axis errors (identity unless sensors.imu asks for them).
  const ImuAxisErrors& imu_axis_errors() const { return imu_axes_; }

  /// Frames delivered (the frames faults.frame_drop_prob and the drop burst take are left out).
  std::size_t frame_count() const { return frame_stamps_.size(); }
  /// Camera-clock stamp of frame k (whole microseconds, as in file names).
  Timestamp frame_stamp(std::size_t k) const { return frame_stamps_[k]; }
  /// IMU-clock (true) time at which frame k was exposed (row 0 of a rolling shutter); the stamp
  /// + the true time offset unless faults.timestamp_jitter moves the stamp.
  Timestamp frame_capture_time(std::size_t k) const { return capture_times_[k]; }
  /// Frame k comes without depth (faults.depth_drop_prob).
  bool depth_dropped(std::size_t k) const { return no_depth_[k]; }
  /// Camera-clock stamp of frame k's depth image: the frame stamp + sensors.depth.time_offset
  /// (whole microseconds); equal to frame_stamp(k) when the offset is 0.
  Timestamp depth_stamp(std::size_t k) const { return frame_stamps_[k] + depth_offset_; }
  /// IMU-clock time at which frame k's depth was exposed (row 0).
  Timestamp depth_capture_time(std::size_t k) const { return capture_times_[k] + depth_offset_; }
  /// True camera pose and motion at frame k.
  CameraMotion camera_at_frame(std::size_t k) const { return trajectory_.camera_at(frame_capture_time(k)); }
  /// True IMU state at any IMU-clock time (biases interpolated between samples).
  ImuStateGt imu_state_at(Timestamp t) const;

  Timestamp t_begin() const { return t_begin_; }
  Timestamp t_end() const { return t_end_; }

 private:
  void synthesize_imu();
  void make_frame_times();
  void remove_imu_gap();

  Scene scene_;
  Eigen::Vector3d shift_;
  SceneGeometry geometry_;
  Trajectory trajectory_;
  SensorCalibration true_calib_, written_calib_;
  std::vector<ImuSample> imu_;
  std::vector<ImuStateGt> states_;
  ImuAxisErrors imu_axes_;
  std::vector<Timestamp> frame_stamps_;  ///< camera clock, as delivered (faults: drops, jitter)
  std::vector<Timestamp> capture_times_; ///< IMU clock, true exposure of each delivered frame
  std::vector<bool> no_depth_;           ///< delivered without depth (faults.depth_drop_prob)
  Timestamp depth_offset_ = 0;  ///< sensors.depth.time_offset in whole microseconds, ns
  Timestamp t_begin_ = 0, t_end_ = 0;
};

}  // namespace pgdvio::sim
