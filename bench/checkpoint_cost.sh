#!/usr/bin/env bash
# What the world's checkpoints cost: open_field in lockstep, RUNS times; each run's world times
# every checkpoint it writes (state to JSON, temporary file, rename, and the flush of
# trajectory.csv and latency.csv it needs: summary.json "checkpoint"). Printed: the write time,
# the ticks per checkpoint, the cost per tick (mean write time / ticks per checkpoint) and its
# share of the tick time (ticking wall time / ticks). Target: <= 5 % of the tick time.
# --compare also runs the scenario with one checkpoint only (checkpoint_s = max_time) and prints
# both real-time factors (end to end, and as noisy as the machine).
#
# Usage: bench/checkpoint_cost.sh [--build DIR] [--domain N] [--scenario FILE] [--runs N] [--compare]
#   --domain N  the DDS domain of the runs (default: a free one, as herd run picks it)
# Exit status: 0 target met, 1 missed, 2 bad arguments, 3 a run did not reach its goal.
set -euo pipefail

. "$(dirname "${BASH_SOURCE[0]}")/common.sh"
BUILD="$ROOT/build" DOMAIN="" SCENARIO="$ROOT/scenarios/open_field.yaml" RUNS=3 COMPARE=0
while [ $# -gt 0 ]; do
  case "$1" in
    --build) BUILD="${2:?--build needs a directory}"; shift 2 ;;
    --domain) DOMAIN="${2:?--domain needs a number}"; shift 2 ;;
    --scenario) SCENARIO="${2:?--scenario needs a file}"; shift 2 ;;
    --runs) RUNS="${2:?--runs needs a number}"; shift 2 ;;
    --compare) COMPARE=1; shift ;;
    -h|--help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;;
    *) echo "checkpoint_cost: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ "$RUNS" =~ ^[1-9][0-9]*$ ]] || { echo "checkpoint_cost: --runs: must be a whole number >= 1, got '$RUNS'" >&2; exit 2; }
need_herd checkpoint_cost "$BUILD"
[ -f "$SCENARIO" ] || { echo "checkpoint_cost: --scenario: no file $SCENARIO" >&2; exit 2; }
scratch_out checkpoint-cost

# run NAME SCENARIO
run() {
  local name=$1 scenario=$2
  local domain_args=()
  [ -z "$DOMAIN" ] || domain_args=(--domain "$DOMAIN")
  if ! "$HERD" run "$scenario" --mode lockstep --no-plot --out "$OUT/$name" "${domain_args[@]}" >"$OUT/$name.log" 2>&1; then
    echo "checkpoint_cost: the $name run failed:" >&2
    tail -n 5 "$OUT/$name.log" >&2
    exit 3
  fi
}
echo "== checkpoint cost: $(basename "$SCENARIO") lockstep, $RUNS runs =="
echo "load      $(cut -d' ' -f1-3 /proc/loadavg) (1/5/15 min; other work on the machine lengthens both)"
for k in $(seq 1 "$RUNS"); do run "default-$k" "$SCENARIO"; done
if [ "$COMPARE" = 1 ]; then
  # One checkpoint (tick 0): the same scenario with checkpoint_s as long as the run may be.
  "$PYTHON" - "$SCENARIO" "$OUT/once.yaml" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
sim = re.search(r"^simulation:\s*\{([^}]*)\}", text, re.M)
if not sim:
    sys.exit("checkpoint_cost: %s: no one-line simulation: {...} to edit" % sys.argv[1])
fields = sim.group(1)
max_time = re.search(r"max_time:\s*([0-9.]+)", fields)
once = "checkpoint_s: %s" % (max_time.group(1) if max_time else "300")
open(sys.argv[2], "w").write(text[:sim.start()] + "simulation: {" + fields + ", " + once + "}" + text[sim.end():])
PY
  for k in $(seq 1 "$RUNS"); do run "once-$k" "$OUT/once.yaml"; done
fi

"$PYTHON" - "$OUT" "$RUNS" "$COMPARE" <<'PY'
import json, os, statistics, sys
out, runs, compare = sys.argv[1], int(sys.argv[2]), sys.argv[3] == "1"
def load(name):
    return json.load(open(os.path.join(out, name, "summary.json")))
rows = []
for k in range(1, runs + 1):
    s = load("default-%d" % k)
    c = s["checkpoint"]
    ticking_s = s["sim_time_s"] / s["real_time_factor"]
    tick_us = ticking_s / s["ticks"] * 1e6
    rows.append({"write_p50": c["write_us"]["p50"], "write_p99": c["write_us"]["p99"],
                 "written": c["written"], "every": c["every_ticks"], "per_tick": c["cost_per_tick_us"],
                 "tick_us": tick_us, "rtf": s["real_time_factor"]})
med = lambda key: statistics.median(r[key] for r in rows)
share = statistics.median(r["per_tick"] / r["tick_us"] for r in rows)
print("checkpoint write p50 / p99     %.0f / %.0f us  (%d written a run, one every %d ticks)" %
      (med("write_p50"), med("write_p99"), med("written"), med("every")))
print("tick time                      %.0f us  (real-time factor %.1f)" % (med("tick_us"), med("rtf")))
print("checkpoint cost per tick       %.1f us = %.2f %% of the tick time  (target <= 5 %%: %s)" %
      (med("per_tick"), 100 * share, "met" if share <= 0.05 else "MISSED"))
if compare:
    once = statistics.median(load("once-%d" % k)["real_time_factor"] for k in range(1, runs + 1))
    print("real-time factor, every 1 s / once   %.2f / %.2f  (ratio %.3f; medians of %d)" %
          (med("rtf"), once, med("rtf") / once, runs))
sys.exit(0 if share <= 0.05 else 1)
PY
