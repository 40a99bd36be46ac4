# One long floor: a single corridor (2.4 m wide) around a 56 m x 26 m block of rooms, plain walls
# on both sides (weak texture, a few doors and notice boards), driven once around and on past the
# start for 16 m, about 170 m. Nothing closes the loop but the revisit of the start corridor, so
# drift shows as walls entered twice. A consumer-grade MEMS IMU (noise and bias walk several times
# the CID-SIMS rig) at 20 Hz frames makes the drift of a long plain corridor visible.
name: long-floor
seed: 1
floor_z: 0.0
ceiling_z: 2.8
walls:
  # outer walls
  - {from: [0, 0], to: [56, 0], texture: plain}
  - {from: [56, 0], to: [56, 26], texture: plain}
  - {from: [56, 26], to: [0, 26], texture: plain}
  - {from: [0, 26], to: [0, 0], texture: plain}
  # the block of rooms the corridor runs around
  - {from: [2.4, 2.4], to: [53.6, 2.4], texture: plain}
  - {from: [53.6, 2.4], to: [53.6, 23.6], texture: plain}
  - {from: [53.6, 23.6], to: [2.4, 23.6], texture: plain}
  - {from: [2.4, 23.6], to: [2.4, 2.4], texture: plain}
boxes:
  # door frames (0.1 m deep, 1.0 m wide, 2.1 m high), few and far apart
  - {min: [12.0, 0.0, 0.0], max: [13.0, 0.1, 2.1], texture: wood}
  - {min: [30.0, 2.3, 0.0], max: [31.0, 2.4, 2.1], texture: wood}
  - {min: [45.0, 0.0, 0.0], max: [46.0, 0.1, 2.1], texture: wood}
  - {min: [55.9, 12.0, 0.0], max: [56.0, 13.0, 2.1], texture: wood}
  - {min: [40.0, 25.9, 0.0], max: [41.0, 26.0, 2.1], texture: wood}
  - {min: [20.0, 23.6, 0.0], max: [21.0, 23.7, 2.1], texture: wood}
  - {min: [0.0, 14.0, 0.0], max: [0.1, 15.0, 2.1], texture: wood}
  # notice boards
  - {min: [22.0, 0.0, 0.9], max: [23.5, 0.15, 1.8], texture: poster}
  - {min: [2.25, 8.0, 0.9], max: [2.4, 9.5, 1.8], texture: poster}
  - {min: [28.0, 25.85, 0.9], max: [29.5, 26.0, 1.8], texture: poster}
trajectory:
  kind: wheeled
  waypoints: [[3, 1.2], [54.8, 1.2], [54.8, 24.8], [1.2, 24.8], [1.2, 1.2], [19, 1.2]]
  speed: 1.0
  camera_height: 0.26
  start_still: 3.0
sensors:
  camera: {rate_hz: 20}
  imu: {gyro_noise: 1.0e-3, gyro_walk: 1.0e-4, accel_noise: 4.0e-3, accel_walk: 1.0e-3,
        gyro_bias_sigma: 1.0e-2, accel_bias_sigma: 0.1}
