#!/usr/bin/env python3
"""The best RMSE ATE that holding the height along the whole drive can give.

    height_oracle.py GROUNDTRUTH.txt ESTIMATE.tum OUT.tum
    pgdvio eval --gt GROUNDTRUTH.txt --est OUT.tum --align se3

OUT.tum is the estimate with its height error removed at every frame: each position keeps its x and
y and takes the true height, the ground truth put in the estimate's frame by the first poses of each
(as revisit_oracle.py does; both frames have +z up). That is what a drift stage that matched every
ghost of the floor to the floor the map already holds, at every frame and perfectly, could give; the
error left is the horizontal one. OUT.tum keeps the estimate's orientations (ATE uses positions)."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from revisit_oracle import load, truth_in_estimate_frame  # noqa: E402


def main(gt_path, est_path, out_path):
    est = load(est_path)
    true_p, _ = truth_in_estimate_frame(load(gt_path), est)
    with open(out_path, 'w') as f:
        f.write('# t x y z qx qy qz qw (height oracle of %s)\n' % est_path)
        for e, p in zip(est, true_p):
            f.write('%.6f %.9f %.9f %.9f %s\n' % (e[0], e[1], e[2], p[2], ' '.join('%.9f' % x for x in e[4:8])))


if __name__ == '__main__':
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
