# Two office rooms (8 m x 10 m each) joined by a doorway: desks, cabinets, bins and boxes,
# richly textured walls, a drive of about 52 m with many turns.
name: office
seed: 2
floor_z: 0.0
ceiling_z: 2.7
walls:
  - {from: [0, 0], to: [16, 0], texture: brick}
  - {from: [16, 0], to: [16, 10], texture: poster}
  - {from: [16, 10], to: [0, 10], texture: noise}
  - {from: [0, 10], to: [0, 0], texture: poster}
  # partition with a doorway at y 4..6
  - {from: [8, 0], to: [8, 4], texture: wood}
  - {from: [8, 6], to: [8, 10], texture: wood}
boxes:
  # room A: desks (0.75 m), cabinets (1.8 m)
  - {min: [1.0, 1.0, 0.0], max: [2.6, 1.8, 0.75], texture: wood}
  - {min: [4.0, 1.0, 0.0], max: [5.6, 1.8, 0.75], texture: wood}
  - {min: [1.0, 8.2, 0.0], max: [2.6, 9.0, 0.75], texture: wood}
  - {min: [4.0, 8.2, 0.0], max: [5.6, 9.0, 0.75], texture: wood}
  - {min: [0.05, 4.0, 0.0], max: [0.55, 5.0, 1.8], texture: noise}
  - {min: [7.4, 0.1, 0.0], max: [7.9, 1.1, 1.8], texture: poster}
  - {min: [3.6, 4.4, 0.0], max: [4.4, 5.6, 0.5], texture: brick}
  # room B
  - {min: [9.0, 1.0, 0.0], max: [10.6, 1.8, 0.75], texture: wood}
  - {min: [12.5, 1.0, 0.0], max: [14.1, 1.8, 0.75], texture: wood}
  - {min: [9.0, 8.2, 0.0], max: [10.6, 9.0, 0.75], texture: wood}
  - {min: [12.5, 8.2, 0.0], max: [14.1, 9.0, 0.75], texture: wood}
  - {min: [15.4, 4.0, 0.0], max: [15.9, 5.2, 1.8], texture: noise}
  - {min: [12.0, 4.5, 0.0], max: [12.6, 5.5, 0.4], texture: poster}
  - {min: [8.1, 8.0, 0.0], max: [8.6, 9.6, 1.2], texture: brick}
cylinders:
  - {center: [3.3, 1.4], radius: 0.15, height: 0.5, texture: noise}
  - {center: [6.5, 8.6], radius: 0.2, height: 1.0, texture: noise}
  - {center: [11.5, 1.4], radius: 0.15, height: 0.5, texture: noise}
  - {center: [15.3, 9.3], radius: 0.3, height: 1.6, texture: noise}
trajectory:
  kind: wheeled
  waypoints: [[2, 3], [6, 3], [6, 7], [2, 7], [2, 3], [5, 3], [5, 5], [11, 5], [11, 3], [14, 3],
              [14, 7], [10, 7], [10, 5], [2, 5], [2, 3]]
  speed: 0.6
  camera_height: 0.9
  start_still: 3.0
  corner_radius: 0.5
  loops: 1
