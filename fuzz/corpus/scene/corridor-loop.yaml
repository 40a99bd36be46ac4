# A floor of long corridors (2.4 m wide) around two office blocks, joined by a middle corridor.
# Plain walls (weak texture), doors, repeated pillars; the drive passes the left corridor and
# both bottom/top corridors twice, about 183 m in all (drift detection on revisits).
name: corridor-loop
seed: 1
floor_z: 0.0
ceiling_z: 2.8
walls:
  # outer walls
  - {from: [0, 0], to: [40, 0], texture: plain}
  - {from: [40, 0], to: [40, 20], texture: plain}
  - {from: [40, 20], to: [0, 20], texture: plain}
  - {from: [0, 20], to: [0, 0], texture: plain}
  # left block
  - {from: [2.4, 2.4], to: [18.8, 2.4], texture: plain}
  - {from: [18.8, 2.4], to: [18.8, 17.6], texture: poster}
  - {from: [18.8, 17.6], to: [2.4, 17.6], texture: plain}
  - {from: [2.4, 17.6], to: [2.4, 2.4], texture: brick}
  # right block
  - {from: [21.2, 2.4], to: [37.6, 2.4], texture: plain}
  - {from: [37.6, 2.4], to: [37.6, 17.6], texture: brick}
  - {from: [37.6, 17.6], to: [21.2, 17.6], texture: plain}
  - {from: [21.2, 17.6], to: [21.2, 2.4], texture: poster}
boxes:
  # door frames on the outer walls (0.1 m deep, 1.0 m wide, 2.1 m high)
  - {min: [6.0, 0.0, 0.0], max: [7.0, 0.1, 2.1], texture: wood}
  - {min: [14.0, 0.0, 0.0], max: [15.0, 0.1, 2.1], texture: wood}
  - {min: [26.0, 0.0, 0.0], max: [27.0, 0.1, 2.1], texture: wood}
  - {min: [34.0, 0.0, 0.0], max: [35.0, 0.1, 2.1], texture: wood}
  - {min: [8.0, 19.9, 0.0], max: [9.0, 20.0, 2.1], texture: wood}
  - {min: [30.0, 19.9, 0.0], max: [31.0, 20.0, 2.1], texture: wood}
  - {min: [39.9, 9.0, 0.0], max: [40.0, 10.0, 2.1], texture: wood}
  - {min: [0.0, 12.0, 0.0], max: [0.1, 13.0, 2.1], texture: wood}
  # doors into the blocks
  - {min: [10.0, 2.3, 0.0], max: [11.0, 2.4, 2.1], texture: wood}
  - {min: [30.0, 17.6, 0.0], max: [31.0, 17.7, 2.1], texture: wood}
  # a notice board and a bench
  - {min: [12.0, 19.85, 0.9], max: [13.5, 20.0, 1.8], texture: poster}
  - {min: [24.0, 0.05, 0.0], max: [25.5, 0.5, 0.45], texture: wood}
cylinders:
  # repeated pillars along the bottom and top corridors
  - {center: [4.0, 0.3], radius: 0.15, height: 2.8, texture: noise, pattern: 1}
  - {center: [10.0, 0.3], radius: 0.15, height: 2.8, texture: noise, pattern: 1}
  - {center: [16.0, 0.3], radius: 0.15, height: 2.8, texture: noise, pattern: 1}
  - {center: [22.0, 0.3], radius: 0.15, height: 2.8, texture: noise, pattern: 1}
  - {center: [28.0, 0.3], radius: 0.15, height: 2.8, texture: noise, pattern: 1}
  - {center: [34.0, 0.3], radius: 0.15, height: 2.8, texture: noise, pattern: 1}
  - {center: [4.0, 19.7], radius: 0.15, height: 2.8, texture: noise, pattern: 1}
  - {center: [10.0, 19.7], radius: 0.15, height: 2.8, texture: noise, pattern: 1}
  - {center: [16.0, 19.7], radius: 0.15, height: 2.8, texture: noise, pattern: 1}
  - {center: [22.0, 19.7], radius: 0.15, height: 2.8, texture: noise, pattern: 1}
  - {center: [28.0, 19.7], radius: 0.15, height: 2.8, texture: noise, pattern: 1}
  - {center: [34.0, 19.7], radius: 0.15, height: 2.8, texture: noise, pattern: 1}
  # a waste bin in the middle corridor
  - {center: [19.2, 10.0], radius: 0.2, height: 0.6, texture: noise}
trajectory:
  kind: wheeled
  waypoints: [[3, 1.2], [38.8, 1.2], [38.8, 18.8], [1.2, 18.8], [1.2, 1.2], [20, 1.2], [20, 18.8],
              [1.2, 18.8], [1.2, 1.2], [3, 1.2]]
  speed: 0.7
  camera_height: 0.26
  start_still: 3.0
  loops: 1
