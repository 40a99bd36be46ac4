%YAML:1.0
model_type: KANNALA_BRANDT
image_width: 64
image_height: 48
projection_parameters:
   k2: 0.01
   k3: -0.002
   k4: 0.0
   k5: 0.0
   mu: 40.0
   mv: 40.0
   u0: 32.0
   :0 v24.0
body_T_cam0%YAML:1.0
model_type: KANNALA_BRAN: !!op