#!/usr/bin/env bash
# What the network in simulated time costs: open_field in lockstep over DDS, without a plan and
# under a plan whose links all act in simulated time (30 ms +- 10 ms and 5 % loss on every link,
# `clock: simulated`), RUNS times each, taking turns so that the machine's load falls on both
# alike. Printed: the real-time factor of each run, the medians, and their ratio.
# Target: the plan keeps >= 80 % of the real-time factor without it.
#
# Usage: bench/simtime_overhead.sh [--build DIR] [--domain N] [--scenario FILE] [--runs N]
#   --domain N  the DDS domain of the runs (default: a free one, as herd run picks it)
# Exit status: 0 target met, 1 missed, 2 bad arguments, 3 a run failed.
set -euo pipefail

. "$(dirname "${BASH_SOURCE[0]}")/common.sh"
BUILD="$ROOT/build" DOMAIN="" SCENARIO="$ROOT/scenarios/open_field.yaml" RUNS=3
while [ $# -gt 0 ]; do
  case "$1" in
    --build) BUILD="${2:?--build needs a directory}"; shift 2 ;;
    --domain) DOMAIN="${2:?--domain needs a number}"; shift 2 ;;
    --scenario) SCENARIO="${2:?--scenario needs a file}"; shift 2 ;;
    --runs) RUNS="${2:?--runs needs a number}"; shift 2 ;;
    -h|--help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;;
    *) echo "simtime_overhead: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ "$RUNS" =~ ^[1-9][0-9]*$ ]] || { echo "simtime_overhead: --runs: must be a whole number >= 1, got '$RUNS'" >&2; exit 2; }
need_herd simtime_overhead "$BUILD"
[ -f "$SCENARIO" ] || { echo "simtime_overhead: --scenario: no file $SCENARIO" >&2; exit 2; }
scratch_out simtime-overhead
cat >"$OUT/plan.yaml" <<'YAML'
faults:
  seed: 3
  links:
    - {from: any, to: any, delay_ms: 30, jitter_ms: 10, loss: 0.05, clock: simulated}
YAML

# run NAME [ARGS...]; a run may end short of the goal under the plan (exit 1), never fail (3).
run() {
  local name=$1; shift
  local domain_args=() rc=0
  [ -z "$DOMAIN" ] || domain_args=(--domain "$DOMAIN")
  "$HERD" run "$SCENARIO" --mode lockstep --no-plot --out "$OUT/$name" "${domain_args[@]}" "$@" >"$OUT/$name.log" 2>&1 || rc=$?
  if [ "$rc" -gt 1 ]; then
    echo "simtime_overhead: the $name run failed (exit $rc):" >&2
    tail -n 5 "$OUT/$name.log" >&2
    exit 3
  fi
}
echo "== simulated-time plan: $(basename "$SCENARIO") lockstep, $RUNS runs each =="
echo "load      $(cut -d' ' -f1-3 /proc/loadavg) (1/5/15 min; other work on the machine skews both)"
for k in $(seq 1 "$RUNS"); do
  run "plain-$k"
  run "simulated-$k" --faults "$OUT/plan.yaml"
done

"$PYTHON" - "$OUT" "$RUNS" <<'PY'
import json, os, statistics, sys
out, runs = sys.argv[1], int(sys.argv[2])
def rtf(name):
    s = json.load(open(os.path.join(out, name, "summary.json")))
    return s["real_time_factor"], s.get("transport"), s.get("simulated_network")
plain = [rtf("plain-%d" % k) for k in range(1, runs + 1)]
sim = [rtf("simulated-%d" % k) for k in range(1, runs + 1)]
for k in range(runs):
    print("run %d    plain %6.2f x (%s)   simulated %6.2f x (%s)" % (k + 1, plain[k][0], plain[k][1], sim[k][0], sim[k][1]))
a, b = statistics.median(r[0] for r in plain), statistics.median(r[0] for r in sim)
ratio = b / a if a > 0 else 0.0
ages = sim[0][2] or {}
print("median   plain %.2f x, simulated %.2f x: ratio %.3f" % (a, b, ratio))
print("ages     observation p50 %s ms, command p50 %s ms (the plan's 30 ms)" %
      (ages.get("observation_age_ms", {}).get("p50"), ages.get("command_age_ms", {}).get("p50")))
ok = ratio >= 0.8
print("  %s simulated-time plan keeps >= 80 %% of the real-time factor (%.3f)" % ("PASS" if ok else "FAIL", ratio))
sys.exit(0 if ok else 1)
PY
