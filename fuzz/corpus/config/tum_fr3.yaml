# TUM RGB-D freiburg3 (Asus Xtion; the benchmark ships its images undistorted).
# Intrinsics from the benchmark (as in ORB-SLAM's TUM3.yaml). An imu.txt in the folder is in the
# camera frame with zero time offset unless set here. Schema: docs/config.md.
dataset:
  format: auto
  depth_scale: 5000
  max_pair_dt: 0.02
sensors:
  camera:
    width: 640
    height: 480
    fx: 535.4
    fy: 539.2
    cx: 320.1
    cy: 247.6
    k1: 0.0
    k2: 0.0
    p1: 0.0
    p2: 0.0
