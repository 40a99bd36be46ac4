#include "pgdvio/sim/sensor_presets.hpp"

namespace pgdvio::sim {

namespace {

/// MPU-6000-class consumer MEMS IMU (docs/simulator.md, "IMU presets", gives each source).
ImuOptions consumer_mems() {
  ImuOptions o;
  o.rate_hz = 200.0;
  o.gyro_noise = 2.4e-4;          // 0.014 °/s/√Hz (BMI055 datasheet; MPU-6000: 0.005)
  o.accel_noise = 3.9e-3;         // 400 µg/√Hz (MPU-6000 datasheet; BMI055: 150)
  o.gyro_walk = 1.0e-4;           // chosen: 3.5x the BMI055 calibration (no datasheet figure)
  o.accel_walk = 1.0e-3;          // chosen: 3.6x the BMI055 calibration (no datasheet figure)
  o.gyro_bias_sigma = 8.7e-3;     // 0.5 °/s residual turn-on bias after a static calibration
  o.accel_bias_sigma = 0.1;       // about 10 mg (datasheet zero-g tolerance ±50 mg before calibration)
  o.gyro_scale_sigma = 0.01;      // sensitivity tolerance ±3 % (MPU-6000) as 3σ
  o.accel_scale_sigma = 0.01;     // initial calibration tolerance ±3 % as 3σ
  o.gyro_misalignment_sigma = 0.007;   // cross-axis sensitivity ±2 % as 3σ
  o.accel_misalignment_sigma = 0.007;  // cross-axis sensitivity ±2 % as 3σ
  return o;
}

/// TUM fr1 Kinect (v1): 640x480 at 30 Hz, fr1 calibration, rolling-shutter colour and IR
/// cameras, structured-light depth.
SensorOptions kinect_v1() {
  SensorOptions s;
  CameraOptions& c = s.camera;
  c.fx = 517.3;  // TUM fr1 calibration (freiburg1)
  c.fy = 516.5;
  c.cx = 318.6;
  c.cy = 255.3;
  c.k1 = 0.2624;
  c.k2 = -0.9531;
  c.p1 = -0.0054;
  c.p2 = 0.0026;
  c.k3 = 1.1633;
  c.readout_time = 0.030;   // rows read out over ~30 ms of the 33 ms frame (MT9M112 colour sensor)
  c.exposure_time = 0.015;  // indoor auto-exposure
  c.blur_samples = 6;
  c.area_samples = 4;       // the pixel integrates light over its area (no texture aliasing)
  DepthOptions& d = s.depth;
  d.min_range = 0.5;
  d.max_range = 5.0;
  d.time_offset = 0.012;    // depth frames 12 ms after colour (fr1 pairs differ by up to 20 ms)
  d.readout_time = 0.030;   // the IR camera (MT9M001) is a rolling shutter too
  d.edge_fattening_px = 3;  // the 9x9 correlation window spreads the foreground ~half its width
  d.dark_threshold = 25.0;
  d.dark_hole_prob = 0.8;
  d.disparity_step = 0.00285;  // (1/8 px) / (f 580 px · baseline 0.075 m): Δz = 2.9 mm at 1 m, 7 cm at 5 m
  ColorOptions& k = s.color;
  k.pixel_noise = 3.0;
  k.gain_drift = 0.15;
  k.wb_red = 1.0;
  k.wb_blue = 1.0;
  k.wb_drift = 0.04;
  return s;
}

/// The CID-SIMS RealSense D455: global-shutter colour (OV9782) and IR (OV9282) sensors,
/// active-stereo depth, BMI055 IMU (the defaults, from cid_sims_calibration.yaml).
SensorOptions realsense_d455() {
  SensorOptions s;
  s.camera.distortion = true;      // the CID-SIMS radtan coefficients
  s.camera.exposure_time = 0.008;  // indoor auto-exposure
  s.camera.blur_samples = 4;
  s.camera.area_samples = 4;      // the pixel integrates light over its area
  DepthOptions& d = s.depth;
  d.min_range = 0.4;
  d.max_range = 6.0;
  d.edge_fattening_px = 2;  // stereo matching window
  d.dark_threshold = 15.0;  // the projector helps, so only very dark surfaces lose depth
  d.dark_hole_prob = 0.5;
  d.disparity_step = 8.4e-4;  // (1/32 px subpixel) / (f 390 px · baseline 0.095 m)
  s.color.gain_drift = 0.08;
  s.color.wb_drift = 0.02;
  return s;
}

}  // namespace

std::optional<SensorOptions> sensor_preset(const std::string& name) {
  if (name == "exact") return SensorOptions{};
  if (name == "kinect_v1") return kinect_v1();
  if (name == "realsense_d455") return realsense_d455();
  return std::nullopt;
}

std::optional<ImuOptions> imu_preset(const std::string& name) {
  if (name == "cid_sims") return ImuOptions{};
  if (name == "consumer_mems") return consumer_mems();
  return std::nullopt;
}

std::vector<std::string> sensor_preset_names() { return {"exact", "kinect_v1", "realsense_d455"}; }
std::vector<std::string> imu_preset_names() { return {"cid_sims", "consumer_mems"}; }

}  // namespace pgdvio::sim
