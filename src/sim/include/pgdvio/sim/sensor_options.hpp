#pragma once
// Sensor defaults of the simulator, modelled on the CID-SIMS rig (RealSense D455 + BMI055,
// ../shared/data/calibration/cid_sims_calibration.yaml). A scene's `sensors:` block overrides
// any of them by name (docs/scene-format.md). The defaults are the exact preset: images obey
// the pinhole/global-shutter model the filter assumes. The real-sensor effects (rolling
// shutter, blur, depth-colour offset, structured-light artefacts, IMU axis errors) are off
// until a preset (sensor_presets.hpp) or a key turns them on.
#include <string>

namespace pgdvio::sim {

struct CameraOptions {
  int width = 640;                 ///< image width, pixels
  int height = 480;                ///< image height, pixels
  double rate_hz = 30.0;           ///< frame rate, Hz
  double fx = 386.52199190267083;  ///< focal length x at 640 px width, pixels
  double fy = 387.32300428823663;  ///< focal length y at 480 px height, pixels
  double cx = 326.5103569741365;   ///< principal point x at 640 px width, pixels
  double cy = 237.40293732598795;  ///< principal point y at 480 px height, pixels
  bool distortion = false;         ///< render with the CID-SIMS radtan coefficients
  double k1 = 0.0;                 ///< explicit radial coefficient (OpenCV plumb_bob); all 0 = none
  double k2 = 0.0;                 ///< explicit radial coefficient
  double p1 = 0.0;                 ///< explicit tangential coefficient
  double p2 = 0.0;                 ///< explicit tangential coefficient
  double k3 = 0.0;                 ///< explicit radial coefficient of r⁶ (radtan) or θ⁷ (equidistant)
  double k4 = 0.0;                 ///< explicit coefficient of θ⁹ (equidistant only)
  std::string distortion_model = "radtan";  ///< model of k1..k4: radtan (plumb_bob) or equidistant
  double readout_time = 0.0;       ///< rolling shutter: time from the first to the last row's exposure, s (0 = global)
  int rows_per_band = 8;           ///< rolling shutter: rows that share one pose (1 = a pose per row)
  double exposure_time = 0.0;      ///< motion blur: exposure of each row, s (0 = instantaneous)
  int blur_samples = 6;            ///< motion blur: sub-frames averaged over the exposure
  int area_samples = 1;            ///< texture samples per pixel over its area (a square k²; 1 = the centre only)

  template <class V> void visit(V& v) {
    v("width", width, "image width, pixels (intrinsics scale with it)");
    v("height", height, "image height, pixels (intrinsics scale with it)");
    v("rate_hz", rate_hz, "frame rate, Hz");
    v("fx", fx, "focal length x for a 640 px wide image, pixels");
    v("fy", fy, "focal length y for a 480 px high image, pixels");
    v("cx", cx, "principal point x for a 640 px wide image, pixels");
    v("cy", cy, "principal point y for a 480 px high image, pixels");
    v("distortion", distortion, "apply the CID-SIMS radtan distortion (k1 k2 p1 p2)");
    v("k1", k1, "radial distortion k1 (plumb_bob; replaces distortion: true)");
    v("k2", k2, "radial distortion k2");
    v("p1", p1, "tangential distortion p1");
    v("p2", p2, "tangential distortion p2");
    v("k3", k3, "radial distortion k3");
    v("k4", k4, "equidistant distortion k4");
    v("distortion_model", distortion_model, "radtan (plumb_bob) or equidistant (Kannala-Brandt)");
    v("readout_time", readout_time, "rolling shutter readout from row 0 to the last row, s");
    v("rows_per_band", rows_per_band, "rows rendered with one pose under a rolling shutter");
    v("exposure_time", exposure_time, "exposure time of a row (motion blur), s");
    v("blur_samples", blur_samples, "sub-frames averaged over the exposure");
    v("area_samples", area_samples, "texture samples averaged over each pixel's area (1, 4, 9, ..., 64; 1 = point sampling)");
  }

  bool explicit_distortion() const {
    return k1 != 0.0 || k2 != 0.0 || p1 != 0.0 || p2 != 0.0 || k3 != 0.0 || k4 != 0.0 || distortion_model != "radtan";
  }
};

struct ImuOptions {
  double rate_hz = 200.0;          ///< sample rate, Hz
  double gyro_noise = 1.829e-4;    ///< gyroscope white noise density, rad/s/√Hz
  double gyro_walk = 2.841e-5;     ///< gyroscope bias random walk, rad/s²/√Hz
  double accel_noise = 1.115e-3;   ///< accelerometer white noise density, m/s²/√Hz
  double accel_walk = 2.764e-4;    ///< accelerometer bias random walk, m/s³/√Hz
  double gyro_bias_sigma = 2e-3;   ///< std of the random initial gyroscope bias per axis, rad/s
  double accel_bias_sigma = 3e-2;  ///< std of the random initial accelerometer bias per axis, m/s²
  bool noise = true;               ///< false: exact readings, zero biases
  double gyro_scale_sigma = 0.0;        ///< std of the per-axis gyroscope scale factor error (relative)
  double gyro_misalignment_sigma = 0.0; ///< std of each off-diagonal gyroscope axis coupling, rad
  double accel_scale_sigma = 0.0;       ///< std of the per-axis accelerometer scale factor error (relative)
  double accel_misalignment_sigma = 0.0;///< std of each off-diagonal accelerometer axis coupling, rad

  template <class V> void visit(V& v) {
    v("rate_hz", rate_hz, "IMU sample rate, Hz");
    v("gyro_noise", gyro_noise, "gyroscope white noise density, rad/s/sqrt(Hz)");
    v("gyro_walk", gyro_walk, "gyroscope bias random walk, rad/s^2/sqrt(Hz)");
    v("accel_noise", accel_noise, "accelerometer white noise density, m/s^2/sqrt(Hz)");
    v("accel_walk", accel_walk, "accelerometer bias random walk, m/s^3/sqrt(Hz)");
    v("gyro_bias_sigma", gyro_bias_sigma, "std of the initial gyroscope bias, rad/s");
    v("accel_bias_sigma", accel_bias_sigma, "std of the initial accelerometer bias, m/s^2");
    v("noise", noise, "false gives exact readings with zero biases");
    v("gyro_scale_sigma", gyro_scale_sigma, "std of the gyroscope scale factor error per axis (relative)");
    v("gyro_misalignment_sigma", gyro_misalignment_sigma, "std of each gyroscope axis coupling, rad");
    v("accel_scale_sigma", accel_scale_sigma, "std of the accelerometer scale factor error per axis (relative)");
    v("accel_misalignment_sigma", accel_misalignment_sigma, "std of each accelerometer axis coupling, rad");
  }

  bool has_axis_errors() const {
    return gyro_scale_sigma != 0.0 || gyro_misalignment_sigma != 0.0 || accel_scale_sigma != 0.0 ||
           accel_misalignment_sigma != 0.0;
  }
};

struct DepthOptions {
  double min_range = 0.3;          ///< nearest valid depth, m
  double max_range = 6.0;          ///< farthest valid depth, m
  bool noise = true;               ///< false: exact depth (still quantized to 1 mm, range-limited)
  double lateral_sigma_px = 0.8;   ///< lateral jitter at normal incidence, pixels (Nguyen 2012)
  double edge_threshold = 0.04;    ///< relative depth jump to a neighbour that makes a hole
  double edge_hole_prob = 0.7;     ///< probability that a depth-edge pixel is a hole
  double grazing_deg = 80.0;       ///< incidence angle beyond which depth is missing, degrees
  double dropout = 0.005;          ///< probability of a random missing pixel
  double time_offset = 0.0;        ///< depth exposed at the colour row-0 time + this, s (stamp of depth/ files)
  double readout_time = 0.0;       ///< rolling shutter of the depth (IR) camera, first to last row, s
  int edge_fattening_px = 0;       ///< foreground depth spreads this far into the background at jumps, pixels
  double dark_threshold = 0.0;     ///< grey level (0..255) below which the pattern is lost (0 = off)
  double dark_hole_prob = 0.0;     ///< probability of a hole on a pixel darker than dark_threshold
  double disparity_step = 0.0;     ///< disparity quantization c of Δz = c z², 1/m (0 = only 1 mm)

  template <class V> void visit(V& v) {
    v("min_range", min_range, "nearest valid depth, m");
    v("max_range", max_range, "farthest valid depth, m");
    v("noise", noise, "false gives exact depth (1 mm quantization and range limits remain)");
    v("lateral_sigma_px", lateral_sigma_px, "lateral jitter at normal incidence, pixels");
    v("edge_threshold", edge_threshold, "relative depth jump that marks a depth edge");
    v("edge_hole_prob", edge_hole_prob, "probability that a depth-edge pixel is missing");
    v("grazing_deg", grazing_deg, "incidence angle beyond which depth is missing, degrees");
    v("dropout", dropout, "probability of a random missing pixel");
    v("time_offset", time_offset, "depth exposed this long after the colour's row 0, s");
    v("readout_time", readout_time, "rolling shutter of the depth camera, first to last row, s");
    v("edge_fattening_px", edge_fattening_px, "foreground depth spreads into the background at jumps, pixels");
    v("dark_threshold", dark_threshold, "grey level below which depth may be missing (0 = off)");
    v("dark_hole_prob", dark_hole_prob, "probability of a hole on a pixel darker than dark_threshold");
    v("disparity_step", disparity_step, "disparity quantization c in dz = c z^2, 1/m (0 = 1 mm only)");
  }
};

struct ColorOptions {
  double pixel_noise = 2.0;        ///< std of the additive pixel noise, grey levels
  double exposure_change = 0.04;   ///< std of the slow per-frame exposure gain change (relative)
  double light_spacing = 4.0;      ///< spacing of the ceiling light grid, m
  double ambient = 0.45;           ///< share of light that does not fall off with distance
  double gain_drift = 0.0;         ///< amplitude of the auto-exposure gain drift over tens of seconds (relative)
  double wb_red = 1.0;             ///< white balance: red gain relative to green
  double wb_blue = 1.0;            ///< white balance: blue gain relative to green
  double wb_drift = 0.0;           ///< amplitude of the slow drift of the red and blue gains (relative)

  template <class V> void visit(V& v) {
    v("pixel_noise", pixel_noise, "std of the additive pixel noise, grey levels");
    v("exposure_change", exposure_change, "std of the slow exposure gain variation (relative)");
    v("light_spacing", light_spacing, "spacing of the ceiling light grid, m");
    v("ambient", ambient, "share of light independent of the distance to the lights (0..1)");
    v("gain_drift", gain_drift, "amplitude of the slow auto-exposure gain drift (relative)");
    v("wb_red", wb_red, "white balance red gain relative to green");
    v("wb_blue", wb_blue, "white balance blue gain relative to green");
    v("wb_drift", wb_drift, "amplitude of the slow drift of the red and blue gains (relative)");
  }
};

struct CalibrationOptions {
  double time_offset = -0.0097648780485;  ///< true t_imu - t_cam (CID-SIMS timeshift_CtoI), s
  double perturb_rotation_deg = 0.0;      ///< error of the written R_ItoC (random axis), degrees
  double perturb_translation = 0.0;       ///< error of the written p_IinC (random direction), m
  double perturb_time_offset = 0.0;       ///< error of the written time offset, s
  double perturb_focal = 0.0;             ///< relative error of the written fx, fy

  template <class V> void visit(V& v) {
    v("time_offset", time_offset, "true t_imu - t_cam, s");
    v("perturb_rotation_deg", perturb_rotation_deg, "error of the written R_ItoC, degrees");
    v("perturb_translation", perturb_translation, "error of the written p_IinC, m");
    v("perturb_time_offset", perturb_time_offset, "error of the written time offset, s");
    v("perturb_focal", perturb_focal, "relative error of the written focal lengths");
  }
};

/// All sensor settings of a simulation.
struct SensorOptions {
  CameraOptions camera;
  ImuOptions imu;
  DepthOptions depth;
  ColorOptions color;
  CalibrationOptions calibration;

  template <class V> void visit(V& v) {
    v.section("camera", camera);
    v.section("imu", imu);
    v.section("depth", depth);
    v.section("color", color);
    v.section("calibration", calibration);
  }
};

}  // namespace pgdvio::sim
