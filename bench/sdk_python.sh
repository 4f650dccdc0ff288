#!/usr/bin/env bash
# What a Python agent costs: open_field in lockstep with every agent herd's own, then with sheep 4
# as examples/python/sheep.py through `herd run --external sheep-4`, in one run of this script:
# both real-time factors and their ratio (target: the Python run keeps at least half).
#
# Usage: bench/sdk_python.sh [--build DIR] [--domain N] [--rounds K]
#   --domain N  the all-herd run's DDS domain, N+1 the Python one's (default: free ones, as herd
#               run picks them)
#   --rounds K  pairs of runs (default 3); the ratio of the medians is printed
# Exit status: 0 measured (target met or not), 2 bad arguments or nothing built, 3 a run failed.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="$ROOT/build" DOMAIN="" ROUNDS=3 SCENARIO="$ROOT/scenarios/open_field.yaml"
while [ $# -gt 0 ]; do
  case "$1" in
    --build) BUILD="${2:?--build needs a directory}"; shift 2 ;;
    --domain) DOMAIN="${2:?--domain needs a number}"; shift 2 ;;
    --rounds) ROUNDS="${2:?--rounds needs a number}"; shift 2 ;;
    -h|--help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;;
    *) echo "sdk_python: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
case "$BUILD" in /*) ;; *) BUILD="$ROOT/$BUILD" ;; esac
HERD="$BUILD/bin/herd" PYTHON=/usr/bin/python3
[ -x "$HERD" ] || { echo "sdk_python: $HERD is not built (scripts/build.sh)" >&2; exit 2; }
ls "$BUILD"/python/herd/_herd*.so >/dev/null 2>&1 ||
  { echo "sdk_python: the herd Python module is not built in $BUILD/python (pybind11-dev, python3-dev)" >&2; exit 2; }
OUT="$(mktemp -d "${TMPDIR:-/tmp}/herd-sdk-python.XXXXXX")"
trap 'rm -rf "$OUT"' EXIT
domain_args() { [ -z "$DOMAIN" ] || echo "--domain $(( DOMAIN + $1 ))"; }

# all-herd: UDP, as a run with an external agent takes it.
all_herd() {
  # shellcheck disable=SC2046
  "$HERD" run "$SCENARIO" --mode lockstep --no-plot --transport udp --out "$OUT/$1" $(domain_args 0) >"$OUT/$1.log" 2>&1 ||
    { echo "sdk_python: the all-herd run failed:" >&2; tail -n 5 "$OUT/$1.log" >&2; exit 3; }
}

# The Python sheep on the line herd run prints for sheep-4, in place of herd-sheep.
python_run() {
  local dir="$OUT/$1" line="" k
  # shellcheck disable=SC2046
  "$HERD" run "$SCENARIO" --mode lockstep --no-plot --out "$dir" $(domain_args 1) --external sheep-4 >"$dir.log" 2>&1 &
  local run_pid=$!
  for k in $(seq 1 600); do
    line=$(grep -m1 '^external sheep-4: ' "$dir.log" 2>/dev/null | sed 's/^external sheep-4: //') && [ -n "$line" ] && break
    sleep 0.1
  done
  [ -n "$line" ] || { echo "sdk_python: herd run printed no command for sheep-4" >&2; kill "$run_pid"; exit 3; }
  line="${line/$BUILD\/bin\/herd-sheep/PYTHONPATH=$BUILD/python $PYTHON $ROOT/examples/python/sheep.py}"
  bash -c "$line" >"$dir.agent.log" 2>&1 &
  local agent_pid=$!
  wait "$run_pid" || { echo "sdk_python: the Python run failed:" >&2; tail -n 5 "$dir.log" >&2; exit 3; }
  wait "$agent_pid" || { echo "sdk_python: the Python sheep failed:" >&2; tail -n 5 "$dir.agent.log" >&2; exit 3; }
}

for k in $(seq 1 "$ROUNDS"); do
  all_herd "all-herd-$k"
  python_run "python-$k"
done

echo "== a Python agent: $(basename "$SCENARIO") lockstep, sheep 4 in Python, $ROUNDS rounds =="
echo "load      $(cut -d' ' -f1-3 /proc/loadavg) (1/5/15 min; other work on the machine skews every run)"
"$PYTHON" - "$OUT" "$ROUNDS" <<'PY'
import json, os, statistics, sys
out, rounds = sys.argv[1], int(sys.argv[2])
def runs(kind):
    return [json.load(open(os.path.join(out, "%s-%d" % (kind, k), "summary.json"))) for k in range(1, rounds + 1)]
base, py = runs("all-herd"), runs("python")
b = statistics.median(s["real_time_factor"] for s in base)
p = statistics.median(s["real_time_factor"] for s in py)
same = all(open(os.path.join(out, "python-%d" % k, "trajectory.csv")).read() ==
           open(os.path.join(out, "all-herd-1", "trajectory.csv")).read() for k in range(1, rounds + 1))
def sheep4_us(kind):  # the agent's own time per tick, median over every round's latency.csv
    us = []
    for k in range(1, rounds + 1):
        for line in open(os.path.join(out, "%s-%d" % (kind, k), "latency.csv")).readlines()[1:]:
            f = line.strip().split(",")
            if f[1] == "sheep-4" and f[4] == "ok":
                us.append(float(f[3]))
    return statistics.median(us)
print("{:<24} {:>10} {:>14} {:>18}".format("", "rtf (med)", "rtt p50 (us)", "sheep-4 agent_us"))
print("{:<24} {:>10.1f} {:>14.0f} {:>18.1f}".format("all-herd", b, statistics.median(s["rtt_us"]["p50"] for s in base),
                                                 sheep4_us("all-herd")))
print("{:<24} {:>10.1f} {:>14.0f} {:>18.1f}".format("sheep 4 in Python", p, statistics.median(s["rtt_us"]["p50"] for s in py),
                                                 sheep4_us("python")))
print("ratio Python / all-herd  %.2f  (target >= 0.5: %s); trajectory identical to all-herd: %s; goal reached: %s"
      % (p / b, "met" if p / b >= 0.5 else "missed", "yes" if same else "NO",
         "yes" if all(s["reached_goal"] for s in base + py) else "NO"))
sys.exit(0 if all(s["reached_goal"] for s in base + py) else 3)
PY
