#!/usr/bin/env bash
# The strategy benchmark (`./scripts/bench.sh --strategies`): every sheepdog strategy herd knows, on
# the shipped scenarios and on HARD_MAPS generated cluttered maps (the formation against a wall, in
# a corner or anywhere), each run once with `herd run --in-process --strategy NAME`. Prints per
# strategy the success rate, time to goal (and per metre of path), sheepdog path length, max and
# mean distortion, contacts, stalls and blocked runs; writes OUT/strategies.csv and OUT/strategies.png; checks the
# targets of docs/strategies.md. Exit status: 0 when every target is met, 1 otherwise.
#
# Environment: BUILD_DIR (default build), HARD_MAPS (60), OUT (BUILD_DIR/bench-strategies),
# STRATEGIES (default: every registered one, from `herd check`).
set -euo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/common.sh"
cd "$ROOT"
BUILD_DIR="$(absolute_dir "${BUILD_DIR:-build}")"
HERD="$BUILD_DIR/bin/herd"
[ -x "$HERD" ] || HERD="$BUILD_DIR/herd/herd"
[ -x "$HERD" ] || { echo "error: no herd binary under $BUILD_DIR (build the target herd)" >&2; exit 3; }
HARD_MAPS="${HARD_MAPS:-60}"
OUT="${OUT:-$BUILD_DIR/bench-strategies}"
rm -rf "$OUT"
mkdir -p "$OUT/maps" "$OUT/runs"

if [ -z "${STRATEGIES:-}" ]; then
  STRATEGIES="$("$HERD" check scenarios/open_field.yaml | sed -n 's/^strategy .*(known: \(.*\))$/\1/p' | tr -d ',')"
fi
echo "== herd strategy benchmark =="
echo "machine    $(nproc) CPUs, $(grep -m1 '^model name' /proc/cpuinfo | sed 's/^model name[[:space:]]*:[[:space:]]*//')"
echo "date       $(date -u +%Y-%m-%d)"
echo "strategies $STRATEGIES"

starts=(wall corner anywhere)
for ((k = 1; k <= HARD_MAPS; k++)); do
  start="${starts[$(( (k - 1) % 3 ))]}"
  "$HERD" generate --sheep 4 --map cluttered --start "$start" --seed "$k" --out "$OUT/maps/hard_${start}_$k.yaml" >/dev/null
done
echo "maps       $(ls scenarios/*.yaml | wc -l) shipped, $HARD_MAPS generated (herd generate --sheep 4 --map cluttered --start wall|corner|anywhere --seed 1..$HARD_MAPS)"

for strategy in $STRATEGIES; do
  mkdir -p "$OUT/runs/$strategy"
  for f in scenarios/*.yaml "$OUT"/maps/*.yaml; do
    name="$(basename "$f" .yaml)"
    kind=hard
    case "$f" in scenarios/*) kind=shipped ;; esac
    dir="$OUT/runs/$strategy/$kind-$name"
    "$HERD" run "$f" --in-process --strategy "$strategy" --out "$dir" --no-plot >"$dir.log" 2>&1 || true
    [ -f "$dir/summary.json" ] || echo "warning: no summary for $strategy on $f (see $dir.log)" >&2
  done
done
exec "$PYTHON" "$ROOT/bench/strategies_report.py" "$OUT"
