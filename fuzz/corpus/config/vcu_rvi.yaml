# VCU-RVI (Occipital Structure Core, ROS1 bags). Values from the authors' own configuration
# (shared/data/calibration/vcu_rvi_struct_core_v2.yaml). Schema: docs/config.md.
dataset:
  format: auto
sensors:
  camera:
    width: 640
    height: 480
    fx: 459.357
    fy: 459.764
    cx: 332.695
    cy: 258.998
    distortion_model: radtan
    k1: 0.0
    k2: 0.0
    p1: 0.0
    p2: 0.0
    k3: 0.0
  # body_T_cam0 as published: maps camera points into the IMU frame.
  T_CtoI: [0.00193013, -0.999997, 0.00115338, -0.00817048,
           -0.999996, -0.0019327, -0.00223606, 0.015075,
           0.00223829, -0.00114906, -0.999997, -0.0110795,
           0.0, 0.0, 0.0, 1.0]
  time_offset: 0.0           # s (td)
  imu:
    # The authors' acc_n, gyr_n, acc_w, gyr_w (inflated on purpose, as VINS uses them).
    accel_noise: 0.1
    gyro_noise: 0.01
    accel_walk: 0.001
    gyro_walk: 0.0001
    rate_hz: 100
  gravity: 9.81
bag:
  color_topic: /cam0/color
  depth_topic: /cam0/depth
  imu_topic: /imu
  accel_scale: -9.81         # its IMU reports acceleration in g with the sign flipped
