# TUM RGB-D freiburg1 (Kinect 1). Intrinsics and the 5-coefficient radtan (OpenCV plumb_bob)
# distortion from the benchmark's calibration page ("Intrinsic Camera Calibration of the Kinect",
# freiburg1 RGB); its k3 = 1.1633 moves the outer image by several pixels. The benchmark's images
# are not undistorted, so the distortion is applied here.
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
    distortion_model: radtan
    k1: 0.2624
    k2: -0.9531
    p1: -0.0054
    p2: 0.0026
    k3: 1.1633
estimator:
  tracker:
    # The Kinect v1 colour camera reads its rows out over about 20 ms: with the true poses, the
    # tracked corners of fr1/rpy reproject at a median 1.63 px with this readout against 1.85 px
    # without it (k3 model, best time offset). docs/real-data.md.
    rolling_shutter_readout: 0.02
