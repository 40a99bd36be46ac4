# Two identical rooms (6 m x 5 m, same furniture, same wall patterns) side by side, joined by a
# corridor: repetitive but distinct structure, where drift detection must not fire falsely.
name: twin-rooms
seed: 4
floor_z: 0.0
ceiling_z: 2.7
walls:
  # room A (x 0..6)
  - {from: [0, 0], to: [6, 0], texture: poster, pattern: 1}
  - {from: [0, 5], to: [0, 0], texture: brick, pattern: 2}
  - {from: [6, 5], to: [0, 5], texture: noise, pattern: 3}
  - {from: [6, 0], to: [6, 2], texture: plain, pattern: 4}
  - {from: [6, 3.2], to: [6, 5], texture: plain, pattern: 4}
  # corridor
  - {from: [6, 2], to: [10, 2], texture: wood, pattern: 5}
  - {from: [6, 3.2], to: [10, 3.2], texture: wood, pattern: 5}
  # room B (x 10..16), the same as A
  - {from: [10, 0], to: [16, 0], texture: poster, pattern: 1}
  - {from: [16, 0], to: [16, 5], texture: brick, pattern: 2}
  - {from: [16, 5], to: [10, 5], texture: noise, pattern: 3}
  - {from: [10, 0], to: [10, 2], texture: plain, pattern: 4}
  - {from: [10, 3.2], to: [10, 5], texture: plain, pattern: 4}
boxes:
  - {min: [1.0, 0.5, 0.0], max: [2.5, 1.3, 0.75], texture: wood, pattern: 6}
  - {min: [4.5, 4.3, 0.0], max: [5.5, 4.9, 1.8], texture: noise, pattern: 7}
  - {min: [11.0, 0.5, 0.0], max: [12.5, 1.3, 0.75], texture: wood, pattern: 6}
  - {min: [14.5, 4.3, 0.0], max: [15.5, 4.9, 1.8], texture: noise, pattern: 7}
cylinders:
  - {center: [2.2, 4.3], radius: 0.25, height: 1.2, texture: noise, pattern: 8}
  - {center: [12.2, 4.3], radius: 0.25, height: 1.2, texture: noise, pattern: 8}
trajectory:
  kind: wheeled
  waypoints: [[1.2, 2.6], [1.2, 2.0], [4.8, 2.0], [4.8, 2.6], [11.2, 2.6], [11.2, 2.0], [14.8, 2.0],
              [14.8, 3.6], [11.2, 3.6], [11.2, 2.6], [4.8, 2.6], [4.8, 3.6], [1.2, 3.6], [1.2, 2.6]]
  speed: 0.6
  camera_height: 0.26
  start_still: 3.0
  corner_radius: 0.4
  loops: 2
