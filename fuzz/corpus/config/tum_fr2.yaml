# TUM RGB-D freiburg2 (Kinect 1). Intrinsics and the 5-coefficient radtan (OpenCV plumb_bob)
# distortion from the benchmark's calibration page ("Intrinsic Camera Calibration of the Kinect",
# freiburg2 RGB). The benchmark's images are not undistorted, so the distortion is applied here.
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
    fx: 520.9
    fy: 521.0
    cx: 325.1
    cy: 249.7
    distortion_model: radtan
    k1: 0.2312
    k2: -0.7849
    p1: -0.0033
    p2: -0.0001
    k3: 0.9172
