#!/usr/bin/env bash
# The scale benchmark: `herd generate` formations of 4 to 200 sheep, each run for 10 s of
# simulated time as separate processes (herd run, lockstep) and in one process without DDS
# (herd run --in-process), then one table with the targets, scale.csv and scale.png. The sizes
# whose start is the target (64 and 100 sheep) are started several times: how many of the tries
# got going, and their startup p50 / max.
# Called by `./scripts/bench.sh --scale`. Exit status: 0 when every target is met, 1 otherwise.
#
# Environment: BUILD_DIR (build), SCALE_SIZES ("4 16 36 64 100 200"), SCALE_STARTS ("64:10 100:10":
# tries per size, 1 for a size not named), SCALE_SIM_TIME (10), SCALE_QOS (empty: herd run
# chooses, reliable below 16 sheep, reliable_large from 16), SCALE_DISCOVERY (auto),
# SCALE_DOMAIN (160), SCALE_OUT (BUILD_DIR/bench-runs/scale-<stamp>).
set -euo pipefail

. "$(dirname "${BASH_SOURCE[0]}")/common.sh"
cd "$ROOT"
BUILD_DIR="$(absolute_dir "${BUILD_DIR:-build}")"
SIZES="${SCALE_SIZES:-4 16 36 64 100 200}"
STARTS="${SCALE_STARTS:-64:10 100:10}"
DISCOVERY="${SCALE_DISCOVERY:-auto}"
SIM_TIME="${SCALE_SIM_TIME:-10}"
QOS="${SCALE_QOS:-}"
QOS_ARGS=()
[ -n "$QOS" ] && QOS_ARGS=(--qos "$QOS")
DOMAIN="${SCALE_DOMAIN:-160}"
OUT="${SCALE_OUT:-$BUILD_DIR/bench-runs/scale-$(date +%Y%m%d-%H%M%S)}"
BIN="$BUILD_DIR/bin"

trap shm_clean EXIT

echo "== herd scale benchmark =="
echo "machine   $(nproc) CPUs, $(grep -m1 '^model name' /proc/cpuinfo | sed 's/^model name[[:space:]]*:[[:space:]]*//')"
echo "load      $(cut -d' ' -f1-3 /proc/loadavg) (1/5/15 min)"
echo "sizes     $SIZES sheep, $SIM_TIME s simulated each, lockstep, qos ${QOS:-chosen by herd run}, discovery $DISCOVERY"
echo "starts    $STARTS (size:tries; 1 try for the others)"
echo "outputs   $OUT"
echo "-- building"
cmake --build "$BUILD_DIR" -j2 --target herd herd-world herd-sheep herd-sheepdog >"$OUT.build.log" 2>&1 ||
  { tail -n 40 "$OUT.build.log"; exit 1; }
rm -f "$OUT.build.log"
mkdir -p "$OUT"

for n in $SIZES; do
  scenario="$OUT/grid$n.yaml"
  "$BIN/herd" generate --sheep "$n" --structure coleader --layout grid --seed 1 --out "$scenario.full"
  # The same formation, cut to the benchmark's simulated time.
  "$PYTHON" - "$scenario.full" "$scenario" "$SIM_TIME" <<'PY'
import sys, yaml
src, dst, t = sys.argv[1], sys.argv[2], float(sys.argv[3])
doc = yaml.safe_load(open(src))
doc.setdefault("simulation", {})
doc["simulation"]["max_time"] = t
doc["simulation"]["mode"] = "lockstep"
yaml.safe_dump(doc, open(dst, "w"), sort_keys=False)
PY
  tries=1
  for s in $STARTS; do [ "${s%%:*}" = "$n" ] && tries="${s#*:}"; done
  for k in $(seq 1 "$tries"); do
    # The first try is run$n (the table's detailed figures), the others run$n.k.
    dir="$OUT/run$n"; [ "$k" -gt 1 ] && dir="$OUT/run$n.$k"
    echo "-- $n sheep: herd run, try $k of $tries (domain $DOMAIN, load $(cut -d' ' -f1 /proc/loadavg))"
    rc=0
    "$BIN/herd" run "$scenario" --out "$dir" --domain "$DOMAIN" "${QOS_ARGS[@]}" --discovery "$DISCOVERY" \
      --no-plot --log-level warn --agent-log-level warn --startup-timeout 60 >"$dir.log" 2>&1 || rc=$?
    echo "   exit $rc (1 = max_time reached, as intended)"
    shm_clean
  done
  echo "-- $n sheep: herd run --in-process"
  "$BIN/herd" run "$scenario" --in-process --out "$OUT/local$n" --no-plot >"$OUT/local$n.log" 2>&1 || true
done

"$PYTHON" "$ROOT/bench/scale_report.py" "$OUT" $SIZES
