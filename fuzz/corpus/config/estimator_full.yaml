dataset:
  format: cid_sims
  depth_scale: 1000
sensors:
  camera: {width: 64, height: 48, fx: 50, fy: 50, cx: 31.5, cy: 23.5, distortion_model: equidistant, k1: 0.01, k4: 0.0}
  T_ItoC: [1, 0, 0, 0.1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]
  time_offset: 0.005
  imu: {gyro_noise: 0.001, gyro_walk: 1e-5, accel_noise: 0.01, accel_walk: 1e-4, rate_hz: 200}
  gravity: 9.81
estimator:
  mode: full
  max_clones: 8
  drift: {}
  tracker: {}
