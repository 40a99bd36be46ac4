#!/bin/bash
# End-to-end speed of `pgdvio run`: per mode, --threads 1 then 2 back to back on one dataset,
# with the real-time factor, the estimator's CPU per frame, the share of time it waited for
# input (run --profile) and the peak RSS (/usr/bin/time). Quote ratios from one run.
#   bench/run_speed.sh DATASET [CONFIG] [MODES]      e.g.
#   pgdvio simulate --scene scenes/office.yaml --duration 10 --out /tmp/office10
#   bench/run_speed.sh /tmp/office10 config/sim.yaml "points planes full"
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${PGDVIO:-$here/build/src/app/pgdvio}"
data="$1"
config="${2:-$here/config/sim.yaml}"
modes="${3:-points planes full}"
out="$(mktemp -d /tmp/run_speed.XXXXXX)"
echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
for m in $modes; do
  for t in 1 2; do
    /usr/bin/time -f "%M" -o "$out/rss" "$bin" run --quiet --profile --threads "$t" --mode "$m" \
      --dataset "$data" --config "$config" --out "$out/${m}_t$t" 2> "$out/${m}_t$t.log"
    python3 - "$out/${m}_t$t/summary.json" "$(cat "$out/rss")" "$m" "$t" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); p = j["profile"]
print(f"{sys.argv[3]} --threads {sys.argv[4]}: real-time factor {j['real_time_factor']:.3f} "
      f"(wall {j['wall_time_s']:.2f} s), estimator CPU per frame {j['timings_ms']['total_cpu']['mean']:.2f} ms, "
      f"waiting for input {100 * p['estimator_wait_share']:.1f} %, peak RSS {int(sys.argv[2]) / 1024:.1f} MB, "
      f"frames left unprepared {p.get('frames_unprepared', 0)}")
PY
  done
done
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "profiles: $out/*.log"
