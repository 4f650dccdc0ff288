#!/usr/bin/env bash
# Where a distributed tick's CPU goes: one lockstep run (open_field, or a `herd generate` grid of
# --sheep N), and while it ticks, every herd process's threads over a window: their context
# switches and CPU per tick, by what each waits in (the main thread, a UDP or shared-memory receive
# thread, Fast DDS's event thread); with --messages also the RTPS submessages of the user topics
# on the loopback per agent and tick (DATA, resent DATA, HEARTBEAT, ACKNACK, GAP). To compare QoS
# profiles, run it once per profile file with HERD_PROFILES set.
#
# Usage: bench/tick_cost.sh [--build DIR] [--scenario FILE | --sheep N] [--sim-time S]
#                           [--domain N] [--window S] [--messages] [-- HERD RUN ARGS...]
#   --sheep N    a grid of N sheep (coleader, seed 1) cut to --sim-time (default 5) s
#   --window S   seconds sampled once the agents tick (default 1.5)
#   --messages   count RTPS submessages on lo: needs root (a packet socket) and UDP, so it adds
#                --transport udp to the run
# Exit status: 0 measured, 2 bad arguments, 3 the run or a sample failed.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="$ROOT/build" SCENARIO="$ROOT/scenarios/open_field.yaml" SHEEP="" SIM_TIME=5 DOMAIN="" WINDOW=1.5
MESSAGES=0 EXTRA=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build) BUILD="${2:?--build needs a directory}"; shift 2 ;;
    --scenario) SCENARIO="${2:?--scenario needs a file}"; shift 2 ;;
    --sheep) SHEEP="${2:?--sheep needs a number}"; shift 2 ;;
    --sim-time) SIM_TIME="${2:?--sim-time needs seconds}"; shift 2 ;;
    --domain) DOMAIN="${2:?--domain needs a number}"; shift 2 ;;
    --window) WINDOW="${2:?--window needs seconds}"; shift 2 ;;
    --messages) MESSAGES=1; shift ;;
    --) shift; EXTRA=("$@"); break ;;
    -h|--help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;;
    *) echo "tick_cost: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ -z "$SHEEP" || "$SHEEP" =~ ^[1-9][0-9]*$ ]] || { echo "tick_cost: --sheep: must be a whole number >= 1, got '$SHEEP'" >&2; exit 2; }
[[ "$WINDOW" =~ ^[0-9]+([.][0-9]+)?$ ]] || { echo "tick_cost: --window: must be seconds, got '$WINDOW'" >&2; exit 2; }
[[ "$SIM_TIME" =~ ^[0-9]+([.][0-9]+)?$ ]] || { echo "tick_cost: --sim-time: must be seconds, got '$SIM_TIME'" >&2; exit 2; }
HERD="$BUILD/bin/herd"
[ -x "$HERD" ] || { echo "tick_cost: $HERD is not built (scripts/build.sh)" >&2; exit 2; }
[ -f "$SCENARIO" ] || { echo "tick_cost: --scenario: no file $SCENARIO" >&2; exit 2; }
if [ "$MESSAGES" = 1 ] && [ "$(id -u)" != 0 ]; then
  echo "tick_cost: --messages needs root (a packet socket on lo)" >&2; exit 2
fi
PYTHON=/usr/bin/python3
[ -x "$PYTHON" ] || PYTHON="$(command -v python3)"
OUT="$(mktemp -d "${TMPDIR:-/tmp}/herd-tick-cost.XXXXXX")"
HERD_PID=""
cleanup() { [ -z "$HERD_PID" ] || kill "$HERD_PID" 2>/dev/null || true; rm -rf "$OUT"; }
trap cleanup EXIT

if [ -n "$SHEEP" ]; then
  "$HERD" generate --sheep "$SHEEP" --structure coleader --layout grid --seed 1 --out "$OUT/full.yaml" >/dev/null
  "$PYTHON" - "$OUT/full.yaml" "$OUT/grid.yaml" "$SIM_TIME" <<'PY'
import sys, yaml
doc = yaml.safe_load(open(sys.argv[1]))
doc.setdefault("simulation", {}).update(max_time=float(sys.argv[3]), mode="lockstep")
with open(sys.argv[2], "w") as f:
    yaml.safe_dump(doc, f, sort_keys=False)
PY
  SCENARIO="$OUT/grid.yaml"
fi
ARGS=(run "$SCENARIO" --mode lockstep --no-plot --out "$OUT/run" --log-level warn --agent-log-level warn)
[ -z "$DOMAIN" ] || ARGS+=(--domain "$DOMAIN")
[ "$MESSAGES" = 0 ] || ARGS+=(--transport udp)
echo "== tick cost: $(basename "$SCENARIO"), load $(cut -d' ' -f1-3 /proc/loadavg), ${HERD_PROFILES:-the installed QoS profiles} =="
"$HERD" "${ARGS[@]}" "${EXTRA[@]}" >"$OUT/run.log" 2>&1 &
HERD_PID=$!
# The window opens half a second after tick 0, past the first ticks' warm-up.
for _ in $(seq 1 600); do
  grep -q "tick 0" "$OUT/run/events.log" 2>/dev/null && break
  kill -0 "$HERD_PID" 2>/dev/null || break
  sleep 0.1
done
sleep 0.5
"$PYTHON" "$ROOT/bench/tick_cost.py" threads "$WINDOW" "$OUT/run" "$OUT/threads.json" &
SAMPLER=$!
[ "$MESSAGES" = 0 ] || "$PYTHON" "$ROOT/bench/tick_cost.py" messages "$WINDOW" "$OUT/messages.json" || exit 3
wait "$SAMPLER" || exit 3
rc=0
wait "$HERD_PID" || rc=$?
HERD_PID=""
if [ "$rc" -gt 1 ]; then
  echo "tick_cost: herd run failed (exit $rc):" >&2
  tail -n 5 "$OUT/run.log" >&2
  # Fast DDS 2.9.1 can abort in the world while a large run's participants leave, after the
  # outputs are written (docs/troubleshooting.md, PDP.cpp): the ticks were measured all the same.
  grep -q '"ticks"' "$OUT/run/summary.json" 2>/dev/null || exit 3
  echo "tick_cost: the run wrote its summary before it failed: its ticks are reported below" >&2
fi
REPORT=("$OUT/run" "$OUT/threads.json")
[ "$MESSAGES" = 0 ] || REPORT+=("$OUT/messages.json")
"$PYTHON" "$ROOT/bench/tick_cost.py" report "${REPORT[@]}" || exit 3
