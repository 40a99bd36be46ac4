"""Feed a simulated sequence to pgdvio frame by frame, as numpy arrays, and print the ATE.

    PYTHONPATH=build/python /usr/bin/python3 examples/feed_simulation.py [SCENE.yaml] [SECONDS]
"""
import sys

import numpy as np
import pgdvio

scene = sys.argv[1] if len(sys.argv) > 1 else "scenes/office.yaml"
seconds = float(sys.argv[2]) if len(sys.argv) > 2 else 8.0
sim = pgdvio.Simulation(scene, duration=seconds, width=320, height=240)
odo = pgdvio.Odometry(sim.calibration, mode="planes")

poses = []
for event in sim:  # time order: ("imu", row) or ("frame", t, color, depth)
    if event[0] == "imu":
        poses.append(odo.add_imu(event[1]))  # [t, gx, gy, gz, ax, ay, az]
    else:
        _, t, color, depth = event  # uint8 (240, 320, 3) BGR, float32 (240, 320) metres
        poses.append(odo.add_frame(t, color, depth))
poses = np.vstack(poses)  # rows [t, px, py, pz, qx, qy, qz, qw], camera in the world

ate = pgdvio.evaluate(sim.ground_truth(), poses, align="se3")
health = odo.health()
print(f"{len(poses)} poses, {len(odo.plane_map())} planes, "
      f"{100 * health['visual_update_share']:.1f} % of frames with a visual update")
print(f"ATE RMSE {ate['rmse']:.4f} m over {ate['pairs']} poses "
      f"(standing still: {ate['standing_still']['rmse']:.4f} m)")
