#!/bin/bash
# Two builds of pgdvio back to back, per mode, `run --profile --threads 2` on one dataset: the
# estimator thread's CPU per frame (and its tracking and plane stages), the reader's read +
# decode and preparation CPU, the process CPU, the share of time waiting for input, peak RSS.
# CPU figures hold at any load; compare the real-time factor only at low load.
#   bench/run_speed_compare.sh BEFORE_BIN AFTER_BIN DATASET [CONFIG] [MODES]      e.g.
#   bench/run_speed_compare.sh /work/main/build/src/app/pgdvio build/src/app/pgdvio /tmp/office10
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
before="$1"; after="$2"; data="$3"
config="${4:-$here/config/sim.yaml}"
modes="${5:-points planes full}"
out="$(mktemp -d /tmp/run_speed_compare.XXXXXX)"
echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
for m in $modes; do
  for which in before after; do
    bin="$before"; [ "$which" = after ] && bin="$after"
    /usr/bin/time -f "%U %S %e %M" -o "$out/$m.$which.time" "$bin" run --quiet --profile --threads 2 \
      --mode "$m" --dataset "$data" --config "$config" --out "$out/${m}_$which" 2> "$out/${m}_$which.log"
    python3 - "$out/${m}_$which" "$out/$m.$which.time" "$m" "$which" <<'PY'
import json, sys
run, timef, mode, which = sys.argv[1:]
j = json.load(open(run + "/summary.json")); p = j["profile"]
user, sys_, wall, rss = open(timef).read().split()
n = p["frames"]
st = {r["stage"]: r for r in p["stages"]}
prep = st.get("input: frame preparation", {}).get("cpu_ms_per_frame") or 0.0
print(f"{mode} {which}: real-time factor {j['real_time_factor']:.2f} (wall {wall} s), process CPU "
      f"{(float(user) + float(sys_)) * 1000 / n:.2f} ms/frame, estimator thread CPU "
      f"{st['estimator: frame total']['cpu_ms_per_frame']:.2f} ms/frame (tracking "
      f"{st['estimator: tracking']['cpu_ms_per_frame']:.2f}, planes {st['estimator: planes']['cpu_ms_per_frame']:.2f}), "
      f"reader read+decode {st['input: frames total']['cpu_ms_per_frame']:.2f}, preparation {prep:.2f}, "
      f"waiting {100 * p['estimator_wait_share']:.1f} %, peak RSS {int(rss) / 1024:.1f} MB, "
      f"queue peak {p['queue_max_mb']:.1f} MB, frames left unprepared {p.get('frames_unprepared', 0)} of {n}")
PY
  done
done
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "profiles: $out/*.log"
