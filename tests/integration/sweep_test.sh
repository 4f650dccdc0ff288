#!/bin/bash
# herd sweep end to end: the smoke sweep (4 runs of open_field), its results.csv, table.md and
# plots; a spec with an unknown key (exit 2, naming the field); a stopped sweep (exit 3, no
# process left behind).
#
# Usage: sweep_test.sh HERD_EXE SOURCE_DIR OUT_DIR
set -u
herd=$1 src=$2 out=$3
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

rm -rf "$out"
mkdir -p "$out"
cd "$src" || exit 1

# --- the smoke sweep ---------------------------------------------------------------------------
"$herd" sweep experiments/smoke_sweep.yaml --out "$out/sweep" --domain-base 170 > "$out/sweep.out" 2> "$out/sweep.err"
rc=$?
[ "$rc" -eq 0 ] || { fail "herd sweep exited $rc"; cat "$out/sweep.err" >&2; }

results="$out/sweep/results.csv"
if [ -f "$results" ]; then
  lines=$(grep -c . "$results")
  [ "$lines" -eq 5 ] || fail "results.csv has $lines lines, expected 4 rows plus the header"
  head -1 "$results" | grep -q '^scenario,loss,qos,seed,exit_code,reached_goal,' ||
    fail "results.csv header: $(head -1 "$results")"
  for col in rtt_us.p99 links.command.loss_ratio max_distortion sim_time_s; do
    head -1 "$results" | tr ',' '\n' | grep -qx "$col" || fail "results.csv lacks column $col"
  done
  # every run ended as an experiment (0: goal, 1: not reached)
  bad=$(tail -n +2 "$results" | awk -F, '$5 != 0 && $5 != 1' | wc -l)
  [ "$bad" -eq 0 ] || fail "$bad runs ended with a status other than 0 or 1"
  for cell in loss0-reliable loss0-best_effort loss0.3-reliable loss0.3-best_effort; do
    grep -q "^open_field,[0-9.]*,.*,runs/open_field-$cell-s1," "$results" || fail "no row for open_field-$cell-s1"
  done
else
  fail "no results.csv"
fi

for cell in loss0-reliable loss0-best_effort loss0.3-reliable loss0.3-best_effort; do
  run="$out/sweep/runs/open_field-$cell-s1"
  for f in faults.yaml herd.log summary.json; do
    [ -s "$run/$f" ] || fail "$run/$f missing or empty"
  done
done
grep -q 'links: \[\]' "$out/sweep/runs/open_field-loss0-reliable-s1/faults.yaml" ||
  fail "loss 0: faults.yaml should hold an empty links list"
grep -q 'loss: 0.3' "$out/sweep/runs/open_field-loss0.3-reliable-s1/faults.yaml" ||
  fail "loss 0.3: faults.yaml lacks the loss"

table="$out/sweep/table.md"
if [ -f "$table" ]; then
  rows=$(grep -c '^| open_field |' "$table")
  [ "$rows" -eq 4 ] || fail "table.md has $rows data rows, expected 4"
else
  fail "no table.md"
fi
for png in success_vs_loss time_vs_loss distortion_vs_loss rtt_cdf; do
  [ -s "$out/sweep/$png.png" ] || fail "$png.png missing or empty"
done
grep -q 'runs' "$out/sweep.err" || fail "no progress on stderr"

# --- a spec with an unknown key ----------------------------------------------------------------
cat > "$out/bad_spec.yaml" <<'SPEC'
name: bad
scenarios: [scenarios/open_field.yaml]
loss: [0]
qos_profile: [reliable]
SPEC
"$herd" sweep "$out/bad_spec.yaml" --out "$out/bad" > /dev/null 2> "$out/bad.err"
rc=$?
[ "$rc" -eq 2 ] || fail "unknown key: exit $rc, expected 2"
grep -q "bad_spec.yaml: qos_profile: unknown field 'qos_profile'" "$out/bad.err" ||
  fail "unknown key: message does not name the field: $(cat "$out/bad.err")"
[ ! -e "$out/bad/results.csv" ] || fail "unknown key: the sweep started anyway"

# --- a scenario path relative to the spec file's directory --------------------------------------
mkdir -p "$out/elsewhere"
cp scenarios/open_field.yaml "$out/elsewhere/of.yaml"
printf 'name: rel\nscenarios: [of.yaml]\nloss: [2]\n' > "$out/elsewhere/rel.yaml"
(cd / && "$herd" sweep "$out/elsewhere/rel.yaml" --out "$out/rel" > /dev/null 2> "$out/rel.err")
rc=$?
[ "$rc" -eq 2 ] && grep -q "rel.yaml: loss\[0\]: a probability must lie in \[0, 1\]" "$out/rel.err" ||
  fail "relative scenario / bad loss: exit $rc: $(cat "$out/rel.err")"

# --- a stopped sweep -----------------------------------------------------------------------------
"$herd" sweep experiments/smoke_sweep.yaml --out "$out/stopped" --domain-base 180 > /dev/null 2> "$out/stopped.err" &
sweep_pid=$!
for _ in $(seq 100); do
  [ -f "$out/stopped/runs/open_field-loss0-reliable-s1/herd.log" ] && break
  sleep 0.1
done
sleep 1
kill -TERM "$sweep_pid"
wait "$sweep_pid"
rc=$?
[ "$rc" -eq 3 ] || fail "stopped sweep: exit $rc, expected 3"
sleep 0.5
if pgrep -f -- "--domain 18[0-3]( |$)" > /dev/null; then
  fail "stopped sweep left processes behind: $(pgrep -af -- '--domain 18[0-3]( |$)')"
fi

if [ "$failures" -ne 0 ]; then
  echo "sweep_test: $failures failure(s); outputs in $out" >&2
  exit 1
fi
echo "sweep_test: ok"
