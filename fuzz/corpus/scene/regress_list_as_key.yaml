# A small apartment: living room, bedroom and kitchen joined by doorways. A low robot camera
# (0.12 m) turns a lot: tight corners and a slow look-around sway while driving.
name: apartment
seed: 3
floor_z: 0.0
ceiling_z: 2.5
walls:
  - {from: [0, 0], to: [9, 0], texture: poster}
  - {from: [9, 0], to: [9, 7], texture: brick}
  - {from: [0, 7], to: [0, 7], texture: noise}
  - {from: [0, 7], to: [0, 0], texture: wood}
  # living | bedroom, door at y 1.5..2.5
  - {from: [5, 0], to: [5, 1.5], texture: plain}
  - {from: [5, 2.5], to: [5, 4], texture: plain}
  # rooms | kitchen, doors at x 1.5..2.5 and 6..7
  - {from: [0, 4], to, [1.5, 4], texture: poster}
  - {from: [2.5, 4], to: [6, 4], texture: poster}
  - {from: [7, 4], to: [9, 4], texture: brick}
boxes:
  - {min: [0.3, 0.3, 0.0], max: [2.3, 1.1, 0.8], texture: noise}     # sofa
  - {min: [3.0, 2.5, 0.0], max: [4.0, 3.4, 0.7], texture: wood}      # table
  - {min: [6.5, 0.3, 0.0], max: [8.7, 2.0, 0.5], texture: poster}    # bed
  - {min: [0.1, 6.3, 0.0], max: [4.0, 6.9, 0.9], texture: wood}      # counter
  - {min: [8.2, 6.2, 0.0], max: [8.9, 6.9, 1.8], texture: plain}     # fridge
  - {min: [4.6, 0.1, 0.0], max: [4.9, 1.2, 1.9], texture: wood}      # shelf
cylinders:
  - {center: [4.5, 3.7], radius: 0.2, height: 1.0, texture: noise}   # plant
  - {center: [8.6, 3.6], radius: 0.15, height: 0.4, texture: noise}  # bin
trajectory:
  kind: wheeled
  waypoints: [[3.0, 1.6], [4.5, 2.0], [6.0, 2.0], [8.3, 2.8], [6.5, 3.4], [6.5, 5.0], [8.0, 5.5],
              [3.0, 5.5], [2.0, 4.8], [2.0, 3.2], [3.0, 1.6]]
  speed: 0.4
  camera_height: 0.12
  start_still: 3.0
  corner_radius: 0.3
  max_yaw_rate: 1.0
  look_around_deg: 25
  look_around_period: 5
  loops: 2
