# Two corridor loops sharing a middle corridor: a floor (44 m x 20 m) with two blocks of rooms,
# driven as a figure of eight (bottom-left, up the middle, around the right loop, up the middle
# again, around the left loop and back to the start), about 152 m. The middle corridor and the
# start are revisited after a whole loop each. Plain walls, few doors; a consumer-grade MEMS IMU
# and 20 Hz frames, as long-floor.
name: figure-eight
seed: 1
floor_z: 0.0
ceiling_z: 2.8
walls:
  # outer walls
  - {from: [0, 0], to: [44, 0], texture: plain}
  - {from: [44, 0], to: [44, 20], texture: plain}
  - {from: [44, 20], to: [0, 20], texture: plain}
  - {from: [0, 20], to: [0, 0], texture: plain}
  # left block
  - {from: [2.4, 2.4], to: [20.8, 2.4], texture: plain}
  - {from: [20.8, 2.4], to: [20.8, 17.6], texture: plain}
  - {from: [20.8, 17.6], to: [2.4, 17.6], texture: plain}
  - {from: [2.4, 17.6], to: [2.4, 2.4], texture: plain}
  # right block
  - {from: [23.2, 2.4], to: [41.6, 2.4], texture: plain}
  - {from: [41.6, 2.4], to: [41.6, 17.6], texture: plain}
  - {from: [41.6, 17.6], to: [23.2, 17.6], texture: plain}
  - {from: [23.2, 17.6], to: [23.2, 2.4], texture: plain}
boxes:
  # door frames
  - {min: [10.0, 0.0, 0.0], max: [11.0, 0.1, 2.1], texture: wood}
  - {min: [33.0, 0.0, 0.0], max: [34.0, 0.1, 2.1], texture: wood}
  - {min: [43.9, 9.0, 0.0], max: [44.0, 10.0, 2.1], texture: wood}
  - {min: [15.0, 19.9, 0.0], max: [16.0, 20.0, 2.1], texture: wood}
  - {min: [0.0, 6.0, 0.0], max: [0.1, 7.0, 2.1], texture: wood}
  - {min: [20.8, 11.0, 0.0], max: [20.9, 12.0, 2.1], texture: wood}
  # notice boards
  - {min: [28.0, 19.85, 0.9], max: [29.5, 20.0, 1.8], texture: poster}
  - {min: [23.05, 5.0, 0.9], max: [23.2, 6.5, 1.8], texture: poster}
trajectory:
  kind: wheeled
  waypoints: [[3, 1.2], [22, 1.2], [22, 18.8], [42.8, 18.8], [42.8, 1.2], [22, 1.2], [22, 18.8],
              [1.2, 18.8], [1.2, 1.2], [3, 1.2]]
  speed: 1.0
  camera_height: 0.26
  start_still: 3.0
sensors:
  camera: {rate_hz: 20}
  imu: {gyro_noise: 1.0e-3, gyro_walk: 1.0e-4, accel_noise: 4.0e-3, accel_walk: 1.0e-3,
        gyro_bias_sigma: 1.0e-2, accel_bias_sigma: 0.1}
