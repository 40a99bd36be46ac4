#!/usr/bin/env python3
"""height_oracle.py keeps an estimate's x and y and gives it the true height in the estimate's frame.

A ground truth drives a loop; the estimate is that loop in a frame turned by 30° about +z and moved,
with a height error that grows 0.01 m/s and a horizontal error that grows 0.02 m/s. The oracle's
output must keep every estimated x, y and orientation and take the true height, so that only the
horizontal error is left."""
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def quat_z(a):
    return (0.0, 0.0, math.sin(a / 2), math.cos(a / 2))


def main():
    yaw, shift = math.radians(30.0), (5.0, -2.0, 1.5)
    c, s = math.cos(yaw), math.sin(yaw)
    gt, est, expected = [], [], []
    for k in range(200):
        t = 0.1 * k
        p = (3.0 * math.cos(0.3 * t), 2.0 * math.sin(0.3 * t), 0.2 * math.sin(0.5 * t))
        heading = 0.3 * t
        gt.append((t, *p, *quat_z(heading)))
        q = (c * p[0] - s * p[1] + shift[0], s * p[0] + c * p[1] + shift[1], p[2] + shift[2])  # the truth in the estimate's frame
        e = (q[0] + 0.02 * t, q[1], q[2] + 0.01 * t)
        est.append((t, *e, *quat_z(heading + yaw)))
        expected.append((t, e[0], e[1], q[2]))
    with tempfile.TemporaryDirectory() as d:
        paths = [os.path.join(d, n) for n in ('gt.txt', 'est.tum', 'out.tum')]
        for path, rows in zip(paths, (gt, est)):
            with open(path, 'w') as f:
                f.write('# t x y z qx qy qz qw\n')
                for r in rows:
                    f.write(' '.join('%.9f' % x for x in r) + '\n')
        subprocess.run([sys.executable, os.path.join(HERE, 'height_oracle.py'), *paths], check=True)
        out = [[float(x) for x in line.split()] for line in open(paths[2]) if not line.startswith('#')]
    assert len(out) == len(est), (len(out), len(est))
    worst = 0.0
    for o, e, x in zip(out, est, expected):
        assert abs(o[0] - x[0]) < 1e-6
        assert abs(o[1] - x[1]) < 1e-9 and abs(o[2] - x[2]) < 1e-9, 'x and y are kept'
        assert all(abs(a - b) < 1e-9 for a, b in zip(o[4:8], e[4:8])), 'orientations are kept'
        worst = max(worst, abs(o[3] - x[3]))
    assert worst < 1e-6, 'the true height in the estimate frame, off by %.3g m' % worst
    print('height oracle: x, y and orientations kept; height within %.1e m of the truth' % worst)


if __name__ == '__main__':
    main()
