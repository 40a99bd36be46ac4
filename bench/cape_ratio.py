#!/usr/bin/env python3
"""Plane extraction against CAPE on the 58 TUM fr3/cabinet key frames, back to back.

Runs build/bench/bench_planes (one configuration) and ../shared/anchors/cape/run on the same
frames, alternately for --rounds rounds, and prints per round both CPU medians (per frame the
best thread-CPU time of the passes, then the median over the frames: the CAPE harness's
definition) and their ratio. Recall: a plane of one extractor is found by the other when, in the
same frame, the other has a plane within --max-angle degrees and --max-dist metres (both in the
n.x = d form, n away from the camera). Quote the ratio of one round; the machine is shared.

  bench/cape_ratio.py                      # 20 px blocks with refinement against CAPE at 20 px cells
  bench/cape_ratio.py --block 10 --cell 10 --rounds 3
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def run_ours(bench, block, refine, planes_file):
    env = dict(os.environ, PGDVIO_BENCH_PLANES_JSON=planes_file)
    flt = f"extract/block:{block}/refine:{1 if refine else 0}/"
    out = subprocess.run([bench, f"--benchmark_filter={flt}", "--benchmark_format=json"], env=env,
                         check=True, capture_output=True, text=True).stdout
    b = json.loads(out)["benchmarks"][0]
    with open(planes_file) as f:
        frames = {fr["frame"]: [(fr_p["n"], fr_p["d"]) for fr_p in fr["planes"]] for fr in json.load(f)["frames"]}
    return b["cpu_median_ms"], b["median_ms"], int(b["frames_timed"]), frames


def run_cape(cape, cell, reps, json_file):
    subprocess.run([cape, "--cell", str(cell), "--reps", str(reps), "--json", json_file], check=True,
                   capture_output=True, text=True)
    with open(json_file) as f:
        r = json.load(f)["results"][0]
    frames = {}
    for fr in r["per_frame"]:
        k = int(re.search(r"(\d+)_depth", os.path.basename(fr["file"])).group(1))
        # CAPE: n.p + d = 0 with n towards the camera; ours: n.p = d with n away from it.
        frames[k] = [([-x for x in p["n"]], p["d_m"]) for p in fr["plane_params"]]
    return r["cpu_median_ms"], r["median_ms"], len(r["per_frame"]), frames


def found_share(a, b, max_angle, max_dist):
    """Share of the planes in `a` that `b` also has (same frame, close normal and distance)."""
    total = hit = 0
    cos_min = math.cos(math.radians(max_angle))
    for k, planes in a.items():
        for n, d in planes:
            total += 1
            hit += any(sum(x * y for x, y in zip(n, m)) / math.sqrt(sum(x * x for x in m)) /
                       math.sqrt(sum(x * x for x in n)) >= cos_min and abs(d - e) <= max_dist
                       for m, e in b.get(k, []))
    return hit / total if total else 0.0, total


def default_cape(bench):
    """anchors/cape/run in the shared folder whose data/ the bench's build reads (its CMakeCache)."""
    cache = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(bench))), "CMakeCache.txt")
    try:
        with open(cache) as f:
            for line in f:
                if line.startswith("PGDVIO_SHARED_DATA:"):
                    return os.path.join(os.path.dirname(line.split("=", 1)[1].strip().rstrip("/")), "anchors", "cape", "run")
    except OSError:
        pass
    return os.path.join(ROOT, "..", "shared", "anchors", "cape", "run")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bench", default=os.path.join(ROOT, "build", "bench", "bench_planes"))
    ap.add_argument("--cape", default=None,
                    help="CAPE's run script (default: anchors/cape/run beside the data folder the build was "
                         "configured with, PGDVIO_SHARED_DATA, else ../shared/anchors/cape/run)")
    ap.add_argument("--block", type=int, default=20, help="our block size, px (10 or 20)")
    ap.add_argument("--no-refine", action="store_true", help="ours without the pixel refinement")
    ap.add_argument("--cell", type=int, default=20, help="CAPE's cell size, px")
    ap.add_argument("--reps", type=int, default=3, help="CAPE's repetitions per frame")
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--max-angle", type=float, default=10.0, help="degrees, for recall")
    ap.add_argument("--max-dist", type=float, default=0.05, help="m, for recall")
    a = ap.parse_args()
    if a.cape is None:
        a.cape = default_cape(a.bench)
    with open("/proc/loadavg") as f:
        load0 = f.read().split()[:3]
    tmp = tempfile.mkdtemp(prefix="cape_ratio_")
    print(f"load average at start: {' '.join(load0)}")
    for r in range(a.rounds):
        ours = run_ours(a.bench, a.block, not a.no_refine, os.path.join(tmp, "ours.json"))
        cape = run_cape(a.cape, a.cell, a.reps, os.path.join(tmp, "cape.json"))
        ours_of_cape, n_cape = found_share(cape[3], ours[3], a.max_angle, a.max_dist)
        cape_of_ours, n_ours = found_share(ours[3], cape[3], a.max_angle, a.max_dist)
        print(f"round {r + 1}: pgdvio {a.block} px{'' if not a.no_refine else ' (no refinement)'}: CPU median "
              f"{ours[0]:.3f} ms (wall {ours[1]:.3f}), {n_ours / max(len(ours[3]), 1):.2f} planes/frame over "
              f"{ours[2]} frames; CAPE {a.cell} px: CPU median {cape[0]:.3f} ms (wall {cape[1]:.3f}), "
              f"{n_cape / max(len(cape[3]), 1):.2f} planes/frame over {cape[2]} frames")
        print(f"  ratio pgdvio / CAPE (CPU): {ours[0] / cape[0]:.3f}; recall: pgdvio finds "
              f"{100 * ours_of_cape:.1f} % of CAPE's planes, CAPE {100 * cape_of_ours:.1f} % of pgdvio's")
        sys.stdout.flush()
    with open("/proc/loadavg") as f:
        print(f"load average at end: {' '.join(f.read().split()[:3])}")


if __name__ == "__main__":
    main()
