#pragma once
// Writes a Simulation as a CID-SIMS folder, so the same reader serves real and simulated data:
//   color/<t>.png          8-bit BGR        (t = camera-clock stamp, seconds, 6 decimals)
//   depth/<td>.png         16-bit millimetres (0 = no value); td = t + sensors.depth.time_offset
//   associations.txt       t color/<t>.png td depth/<td>.png
//   imu.txt                t gx gy gz ax ay az            (IMU clock, rad/s, m/s²)
//   groundtruth.txt        t tx ty tz qx qy qz qw         (camera in {G}, TUM, camera clock)
//   calibration.yaml       OpenCV FileStorage, the keys of cid_sims_calibration.yaml (as written,
//                          i.e. perturbed when the scene asks; the truth is in calibration_true.yaml)
//   planes_gt.json         every planar surface: id, kind, normal, d, polygon ({G})
//   imu_state_gt.txt       t px py pz qx qy qz qw vx vy vz bgx bgy bgz bax bay baz (IMU in {G})
//   scene.yaml             a copy of the scene file
//   imu_axes_true.yaml     the IMU's scale/misalignment matrices (only when sensors.imu has them)
#include <functional>
#include <string>

#include "pgdvio/sim/simulation.hpp"

namespace pgdvio::sim {

/// Called after each frame with (frames done, total frames).
using Progress = std::function<void(std::size_t, std::size_t)>;

/// Writes the whole sequence into `dir` (created if needed). Throws InputError on I/O failure.
/// Frames are rendered and encoded on `threads` threads (0: one per core); the files do not
/// depend on the thread count.
void write_cid_sims(const Simulation& sim, const std::string& dir, const Progress& progress = {}, int threads = 0);

/// The CID-SIMS calibration file for `calib` (OpenCV FileStorage YAML text).
std::string calibration_yaml(const SensorCalibration& calib);

/// imu_axes_true.yaml text: gyro_axes and accel_axes (reading = M · truth + bias + noise).
std::string imu_axes_yaml(const ImuAxisErrors& axes);

/// planes_gt.json text for a scene geometry.
std::string planes_json(const Simulation& sim);

/// Stamp in seconds with 6 decimals, as used in file names (exact for whole microseconds).
std::string stamp_name(Timestamp t);

}  // namespace pgdvio::sim
