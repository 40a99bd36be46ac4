# TUM RGB-D freiburg1 (Kinect 1). Intrinsics from the benchmark's calibration page. Its radial
# distortion has a large k3 (1.1633) that the radtan model (k1 k2 p1 p2) cannot hold, and
# k1, k2 without k3 are further from the truth than none, so distortion is left at zero.
# An imu.txt in the folder (e.g. from `pgdvio simulate-imu`) is in the camera frame with zero
# time offset; set sensors.T_ItoC / sensors.time_offset if yours is not. Schema: docs/config.md.
dataset:
  format: auto
  depth_scale: 5000
  max_pair_dt: 0.02
sensors:
  camera:
    width: 640
    height: 480
    fx: 517.3
    fy: 516.5
    cx: 318.6
    cy: 255.3
    k1: 0.0
    k2: 0.0
    p1: 0.0
    p2: 0.0
