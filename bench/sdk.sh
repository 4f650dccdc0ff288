#!/usr/bin/env bash
# What an agent of your own costs: open_field in lockstep with every agent herd's own, then with
# sheep 4 as the C++ SDK example (examples/cpp, built against an installed prefix) through
# `herd run --external sheep-4`, in one run of this script: both real-time factors (medians of
# --repeat alternating pairs) and their ratio. scripts/bench.sh calls it (and
# `scripts/bench.sh --sdk` alone).
#
# Usage: bench/sdk.sh [--build DIR] [--domain N] [--repeat K]
#   --repeat K  pairs of runs, all-herd then SDK, alternating (default 3)
#   --domain N  the all-herd run's DDS domain, N+1 the C++ SDK one's (default: free ones, as herd
#               run picks them)
# Exit status: 0 measured, 3 a run failed or did not reach its goal.
set -euo pipefail

. "$(dirname "${BASH_SOURCE[0]}")/common.sh"
BUILD="$ROOT/build" DOMAIN="" REPEAT=3 SCENARIO="$ROOT/scenarios/open_field.yaml"
while [ $# -gt 0 ]; do
  case "$1" in
    --build) BUILD="${2:?--build needs a directory}"; shift 2 ;;
    --domain) DOMAIN="${2:?--domain needs a number}"; shift 2 ;;
    --repeat) REPEAT="${2:?--repeat needs a number}"; shift 2 ;;
    -h|--help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;;
    *) echo "sdk: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
BUILD="$(absolute_dir "$BUILD")"
need_herd sdk "$BUILD"
scratch_out sdk-bench

# The SDK as a user has it: installed, and the example built against the prefix.
cmake --install "$BUILD" --prefix "$OUT/prefix" >"$OUT/install.log" 2>&1 ||
  { echo "sdk: cmake --install failed:" >&2; tail -n 5 "$OUT/install.log" >&2; exit 3; }
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
{ cmake -S "$ROOT/examples/cpp" -B "$OUT/example" -DCMAKE_PREFIX_PATH="$OUT/prefix" \
        -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" && cmake --build "$OUT/example" -j2; } >"$OUT/example.log" 2>&1 ||
  { echo "sdk: building examples/cpp failed:" >&2; tail -n 5 "$OUT/example.log" >&2; exit 3; }

# all-herd NAME: every agent herd's own, on udp as the external run takes it (--transport auto
# picks udp with --external).
all_herd() {
  local dir="$OUT/$1"
  # shellcheck disable=SC2046
  if ! "$HERD" run "$SCENARIO" --mode lockstep --no-plot --transport udp --out "$dir" $(domain_args 0) \
       >"$dir.log" 2>&1; then
    echo "sdk: the $1 run failed:" >&2; tail -n 5 "$dir.log" >&2; exit 3
  fi
}
domain_args() { [ -z "$DOMAIN" ] || echo "--domain $(( DOMAIN + $1 ))"; }

# external NAME COMMAND...: open_field with sheep 4 started by COMMAND plus herd run's flags.
external() {
  local name=$1; shift
  local dir="$OUT/$name"
  # shellcheck disable=SC2046
  "$HERD" run "$SCENARIO" --mode lockstep --no-plot --out "$dir" $(domain_args 1) --external sheep-4 \
    >"$dir.log" 2>&1 &
  local run_pid=$! line="" k
  for k in $(seq 1 600); do
    line=$(grep -m1 '^external sheep-4: ' "$dir.log" 2>/dev/null | sed 's/^external sheep-4: //') && [ -n "$line" ] && break
    sleep 0.1
  done
  [ -n "$line" ] || { echo "sdk: herd run printed no command for sheep-4" >&2; kill "$run_pid"; exit 3; }
  # The printed line starts herd-sheep; the same flags start the agent measured here.
  line="${line/$BUILD\/bin\/herd-sheep/$*}"
  bash -c "$line" >"$dir.agent.log" 2>&1 &
  local agent_pid=$!
  wait "$run_pid" || { echo "sdk: the $name run failed:" >&2; tail -n 5 "$dir.log" >&2; exit 3; }
  wait "$agent_pid" || true
}

PY_ROW=""
ls "$BUILD"/python/herd/_herd*.so >/dev/null 2>&1 && PY_ROW=python ||
  echo "sdk: no Python row: the herd Python module is not built in $BUILD/python (pybind11-dev, python3-dev)" >&2
for k in $(seq 1 "$REPEAT"); do
  all_herd "all-herd.$k"
  external "cpp.$k" "$OUT/example/my-sheep"
  # sheep 4 as examples/python/sheep.py, when the herd Python module is built
  [ -z "$PY_ROW" ] || external "python.$k" PYTHONPATH="$BUILD/python" "$PYTHON" "$ROOT/examples/python/sheep.py"
done

echo "== an agent of your own: $(basename "$SCENARIO") lockstep, sheep 4 outside herd =="
echo "load      $(cut -d' ' -f1-3 /proc/loadavg) (1/5/15 min; other work on the machine skews every run)"
"$PYTHON" - "$OUT" "$REPEAT" all-herd cpp $PY_ROW <<'PY'
import json, os, statistics, sys
out, repeat, names = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
label = {"all-herd": "all-herd", "cpp": "sheep 4 in the C++ SDK", "python": "sheep 4 in Python"}
rows, ok = {}, True
for n in names:
    runs = [json.load(open(os.path.join(out, f"{n}.{k}", "summary.json"))) for k in range(1, repeat + 1)
            if os.path.exists(os.path.join(out, f"{n}.{k}", "summary.json"))]
    if not runs:
        continue
    ok = ok and all(s.get("reached_goal") for s in runs)
    rows[n] = (statistics.median(s["real_time_factor"] for s in runs),
               statistics.median(s.get("rtt_us", {}).get("p50", float("nan")) for s in runs),
               [s["real_time_factor"] for s in runs], all(s.get("reached_goal") for s in runs))
base = rows["all-herd"][0]
print(f"medians of {repeat} runs each, alternating")
print("{:<26} {:>8} {:>8} {:>13} {:>6}  {}".format("", "rtf", "ratio", "rtt p50 (us)", "goal", "each rtf"))
for n, (rtf, rtt, each, goal) in rows.items():
    print("{:<26} {:>8.1f} {:>8.2f} {:>13.0f} {:>6}  {}".format(label.get(n, n), rtf, rtf / base if base else float("nan"),
                                                               rtt, "yes" if goal else "NO", " ".join(f"{x:.1f}" for x in each)))
sys.exit(0 if ok else 3)
PY
