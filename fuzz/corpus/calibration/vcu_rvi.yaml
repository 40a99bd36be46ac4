%YAML:1.0
model_type: PINHOLE
image_width: 64
image_height: 48
projection_parameters:
   fx: 46.0
   fy: 46.0
   cx: 33.0
   cy: 26.0
distortion_parameters:
   k1: 0.0
   k2: 0.0
   p1: 0.0
   p2: 0.0
body_T_cam0: !!opencv-matrix
   rows: 4
   cols: 4
   dt: d
   data: [0., -1., 0., -0.008, -1., 0., 0., 0.015, 0., 0., -1., -0.011, 0., 0., 0., 1.]
td: 0.0
acc_n: 0.1
gyr_n: 0.01
acc_w: 0.001
gyr_w: 0.0001
g_norm: 9.81
