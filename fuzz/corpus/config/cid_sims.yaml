# CID-SIMS (RealSense D455 colour + depth, its BMI055 IMU at 200 Hz).
# Values from the dataset's calibration.yaml (shared/data/calibration/cid_sims_calibration.yaml).
# A CID-SIMS folder carries its own calibration.yaml; these values replace it, so this preset
# also reads CID-SIMS-layout folders that lack one. Schema: docs/config.md.
dataset:
  format: auto
  depth_scale: 1000          # depth PNGs in millimetres
sensors:
  camera:
    width: 640
    height: 480
    fx: 386.52199190267083
    fy: 387.32300428823663
    cx: 326.5103569741365
    cy: 237.40293732598795
    k1: -0.04604118637879282
    k2: 0.03505887527496214
    p1: 0.0001787943036668921
    p2: -0.00024723627967045646
  T_ItoC: [0.9999691, 0.00720362, -0.00314765, -0.02707507,
           -0.0071841, 0.99995517, 0.0061682, -0.004337,
           0.00319195, -0.0061454, 0.99997602, -0.01595186,
           0.0, 0.0, 0.0, 1.0]
  time_offset: -0.0097648780485   # s, t_imu = t_cam + time_offset (timeshift_CtoI)
  imu:
    gyro_noise: 0.000182936867769
    gyro_walk: 2.84078581073e-05
    accel_noise: 0.00111496108364
    accel_walk: 0.000276384606561
    rate_hz: 200
  gravity: 9.81
