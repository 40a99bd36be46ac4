%YAML:1.0
cam_width: 64
cam_height: 48
cam_k: !!opencv-matrix
  rows: 4
  cols: 1
  dt: d
  data: [50., 50., 31.5, 23.5]
distortion_model: radtan
cam_d: !!opencv-matrix
  rows: 5
  cols: 1
  dt: d
  data: [0.01, -0.002, 0.0001, 0.0002, 0.0]
T_ItoC: !!opencv-matrix
  rows: 4
  cols: 4
  dt: d
  data: [1., 0., 0., 0.01, 0., 1., 0., 0.02, 0., 0., 1., 0.03, 0., 0., 0., 1.]
timeshift_CtoI: -0.01
gyroscope_noise_density: 0.0002
gyroscope_random_walk: 0.00001
accelerometer_noise_density: 0.002
accelerometer_random_walk: 0.0003
imu_rate: 200
gravity: 9.81
depth_factor: 1000.
