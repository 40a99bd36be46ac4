#!/usr/bin/env python3
"""The best RMSE ATE that a correction at the revisits can give a filter that never edits its past.

    revisit_oracle.py GROUNDTRUTH.txt ESTIMATE.tum OUT.tum
    pgdvio eval --gt GROUNDTRUTH.txt --est OUT.tum --align se3

The estimate is taken as it is until the ground truth comes back within 1 m of a place it passed at
least 60 s before (a revisit). There it is moved rigidly, by a yaw about gravity (+z) and a
translation, so that its position and yaw errors become the ones it had at that first visit: what a
de-drift update does when it aligns the current planes perfectly with the old ones, held fixed. From
then on the estimate moves as the filter moved it, turned by the corrected yaw, until the next
revisit frame. OUT.tum keeps the estimate's orientations (ATE uses positions).

Both trajectories are TUM files (t x y z qx qy qz qw); the ground truth is put in the estimate's frame
by the first poses of each (the filter starts at rest, where both agree)."""
import bisect
import math
import sys

REVISIT_RADIUS_M = 1.0
REVISIT_AGE_S = 60.0


def load(path):
    return [[float(x) for x in line.split()] for line in open(path) if line.strip() and not line.startswith('#')]


def quat_to_matrix(x, y, z, w):
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def transpose(a):
    return [[a[j][i] for j in range(3)] for i in range(3)]


def apply(a, v):
    return [sum(a[i][k] * v[k] for k in range(3)) for i in range(3)]


def rot_z(angle):
    c, s = math.cos(angle), math.sin(angle)
    return [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]


def wrap(angle):
    return (angle + math.pi) % (2 * math.pi) - math.pi


def truth_in_estimate_frame(gt, est):
    """The true position and orientation at each estimated pose's time, in the estimate's {G}: the
    ground truth moved so that its first pose is the estimate's first pose."""
    gt_t = [g[0] for g in gt]

    def nearest(t):
        i = bisect.bisect_left(gt_t, t)
        return gt[min((j for j in (i - 1, i) if 0 <= j < len(gt)), key=lambda j: abs(gt_t[j] - t))]

    g0, e0 = nearest(est[0][0]), est[0]
    frame = mul(quat_to_matrix(*e0[4:8]), transpose(quat_to_matrix(*g0[4:8])))  # gt {G} → estimate {G}
    true_p, true_R = [], []
    for e in est:
        g = nearest(e[0])
        p = apply(frame, [g[1] - g0[1], g[2] - g0[2], g[3] - g0[3]])
        true_p.append([p[i] + e0[1 + i] for i in range(3)])
        true_R.append(mul(frame, quat_to_matrix(*g[4:8])))
    return true_p, true_R


def main(gt_path, est_path, out_path):
    gt, est = load(gt_path), load(est_path)
    true_p, true_R = truth_in_estimate_frame(gt, est)

    R_c, t_c = rot_z(0.0), [0.0, 0.0, 0.0]  # the corrections so far: p' = R_c p + t_c
    out_p, out_yaw_err, revisits, first = [], [], 0, None
    for k, e in enumerate(est):
        p = [a + b for a, b in zip(apply(R_c, e[1:4]), t_c)]
        R_err = mul(mul(R_c, quat_to_matrix(*e[4:8])), transpose(true_R[k]))
        yaw_err = wrap(math.atan2(R_err[1][0], R_err[0][0]))
        best = None
        for j in range(k):
            if est[j][0] > e[0] - REVISIT_AGE_S:
                break
            dist = math.dist(true_p[j], true_p[k])
            if dist < REVISIT_RADIUS_M and (best is None or dist < best[0]):
                best = (dist, j)
        if best:
            j = best[1]
            revisits += 1
            first = first if first is not None else e[0]
            R_c = mul(rot_z(wrap(out_yaw_err[j] - yaw_err)), R_c)
            p = [true_p[k][i] + out_p[j][i] - true_p[j][i] for i in range(3)]
            q = apply(R_c, e[1:4])
            t_c = [p[i] - q[i] for i in range(3)]
            yaw_err = out_yaw_err[j]
        out_p.append(p)
        out_yaw_err.append(yaw_err)
    with open(out_path, 'w') as f:
        f.write('# t x y z qx qy qz qw (revisit oracle of %s)\n' % est_path)
        for k, e in enumerate(est):
            f.write('%.6f %.9f %.9f %.9f %s\n' % (e[0], *out_p[k], ' '.join('%.9f' % x for x in e[4:8])))
    print('%d revisit frames, the first at %s s' % (revisits, '%.1f' % first if first is not None else '-'))


if __name__ == '__main__':
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
