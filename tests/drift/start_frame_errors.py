#!/usr/bin/env python3
"""Errors of one or more estimates against the truth in the frame the run began in, per time bin.

    start_frame_errors.py GROUNDTRUTH.txt ESTIMATE.tum [ESTIMATE.tum ...] [--bin S]

The ground truth is put in each estimate's {G} by the first poses of both (revisit_oracle.py), so
the errors are those the filter has against where it started, not after a fitted alignment: for
each bin of S seconds (10 by default) the mean position error (x, y, z of the estimate's {G}, m)
and yaw error (degrees, about +z) of each estimate, side by side, and the true position at the
bin's start."""
import os
import sys
import math

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from revisit_oracle import load, truth_in_estimate_frame, quat_to_matrix, mul, transpose  # noqa: E402


def errors(gt, est):
    true_p, true_R = truth_in_estimate_frame(gt, est)
    rows = []
    for e, p, R in zip(est, true_p, true_R):
        D = mul(quat_to_matrix(*e[4:8]), transpose(R))
        rows.append((e[0], e[1] - p[0], e[2] - p[1], e[3] - p[2], math.degrees(math.atan2(D[1][0], D[0][0])), p))
    return rows


def main(argv):
    bin_s = 10.0
    if '--bin' in argv:
        i = argv.index('--bin')
        bin_s = float(argv[i + 1])
        argv = argv[:i] + argv[i + 2:]
    if len(argv) < 2:
        sys.exit(__doc__)
    gt = load(argv[0])
    runs = [errors(gt, load(path)) for path in argv[1:]]
    print('t0 ' + ' | '.join('ex ey ez yaw (%s)' % os.path.basename(os.path.dirname(p)) for p in argv[1:]) + ' | truth')
    b = runs[0][0][0]
    while b < runs[0][-1][0]:
        line, pos = '%6.0f ' % b, None
        for rows in runs:
            m = [x for x in rows if b <= x[0] < b + bin_s]
            if not m:
                continue
            pos = m[0][5]
            line += ' %+.2f %+.2f %+.2f %+.2f |' % tuple(sum(x[k] for x in m) / len(m) for k in (1, 2, 3, 4))
        print(line + (' (%.1f, %.1f)' % (pos[0], pos[1]) if pos else ''))
        b += bin_s


if __name__ == '__main__':
    main(sys.argv[1:])
