#!/usr/bin/env python3
"""start_frame_errors.py gives each estimate's mean position and yaw error per time bin, against the
truth put in the estimate's frame by the first poses.

A ground truth drives a loop for 20 s. One estimate is that loop in a frame turned by 30° about +z
and moved, with a position error (0.2, -0.12, 0.04) m/s × t in its own frame and a yaw error of
0.32°/s × t, both zero at the first pose; the other is the same loop without error. With 10 s bins
the first estimate's mean errors are those rates times the bins' mean times (4.95 s and 14.95 s),
the second's are zero, and each line ends with the truth at the bin's start in the estimate's
frame."""
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
RATE = (0.2, -0.12, 0.04)  # m/s, in the estimate's frame
YAW_RATE = 0.32  # degrees/s


def quat_z(a):
    return (0.0, 0.0, math.sin(a / 2), math.cos(a / 2))


def main():
    yaw, shift = math.radians(30.0), (5.0, -2.0, 1.5)
    c, s = math.cos(yaw), math.sin(yaw)
    gt, drifting, exact, truth_in_est = [], [], [], []
    for k in range(200):
        t = 0.1 * k
        p = (3.0 * math.cos(0.3 * t), 2.0 * math.sin(0.3 * t), 0.2 * math.sin(0.5 * t))
        heading = 0.3 * t
        gt.append((t, *p, *quat_z(heading)))
        q = (c * p[0] - s * p[1] + shift[0], s * p[0] + c * p[1] + shift[1], p[2] + shift[2])
        truth_in_est.append(q)
        exact.append((t, *q, *quat_z(heading + yaw)))
        e = tuple(q[i] + RATE[i] * t for i in range(3))
        drifting.append((t, *e, *quat_z(heading + yaw + math.radians(YAW_RATE * t))))
    with tempfile.TemporaryDirectory() as d:
        paths = {}
        for name, rows in (('gt', gt), ('drifting', drifting), ('exact', exact)):
            sub = os.path.join(d, name)
            os.mkdir(sub)
            paths[name] = os.path.join(sub, 'trajectory.tum')
            with open(paths[name], 'w') as f:
                f.write('# t x y z qx qy qz qw\n')
                for r in rows:
                    f.write(' '.join('%.9f' % x for x in r) + '\n')
        out = subprocess.run([sys.executable, os.path.join(HERE, 'start_frame_errors.py'), paths['gt'],
                              paths['drifting'], paths['exact']], check=True, capture_output=True, text=True).stdout
    lines = out.strip().split('\n')
    assert '(drifting)' in lines[0] and '(exact)' in lines[0], lines[0]
    bins = lines[1:]
    assert len(bins) == 2, out
    for b, line in enumerate(bins):
        fields = line.split('|')
        t0 = float(fields[0].split()[0])
        assert abs(t0 - 10.0 * b) < 1e-9, line
        first = [float(x) for x in fields[0].split()[1:]]
        second = [float(x) for x in fields[1].split()]
        mean_t = 10.0 * b + 4.95
        expected = [RATE[0] * mean_t, RATE[1] * mean_t, RATE[2] * mean_t, YAW_RATE * mean_t]
        for got, want in zip(first, expected):
            assert abs(got - want) <= 0.006, (line, expected)
        assert all(abs(x) <= 0.005 for x in second), line
        tx, ty = (float(v) for v in fields[2].strip().strip('()').split(','))
        q = truth_in_est[100 * b]
        assert abs(tx - q[0]) <= 0.06 and abs(ty - q[1]) <= 0.06, (line, q)
    print('start-frame errors: the drifting estimate\'s bin means within 0.006 of the known errors, the exact one\'s zero')


if __name__ == '__main__':
    main()
