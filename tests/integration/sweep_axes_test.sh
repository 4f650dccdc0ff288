#!/bin/bash
# herd sweep over delay_ms (in simulated time) x strategy x 2 seeds: every cell runs, results.csv
# has a column per axis, cells that must differ do (an axis the sweep ignored would give equal
# trajectories), max_time ends the runs, and plot_sweep.py draws any axis against any metric as a
# real PNG.
#
# Usage: sweep_axes_test.sh HERD_EXE SOURCE_DIR OUT_DIR
set -u
herd=$1 src=$2 out=$3
share=$(dirname "$herd")/../share/herd
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

rm -rf "$out"
mkdir -p "$out"
cd "$src" || exit 1

cat > "$out/axes.yaml" <<SPEC
name: axes
scenarios: [scenarios/open_field.yaml]
delay_ms: [0, 200]
clock: simulated
strategy: [paper, routed]
max_time: 20
seeds: [1, 2]
SPEC
"$herd" sweep "$out/axes.yaml" --out "$out/sweep" --jobs 2 > "$out/sweep.out" 2> "$out/sweep.err"
rc=$?
[ "$rc" -eq 0 ] || { fail "herd sweep exited $rc"; cat "$out/sweep.err" >&2; }

results="$out/sweep/results.csv"
[ -f "$results" ] || { echo "FAIL: no results.csv" >&2; exit 1; }
# a column by name: col NAME prints that column of every data row
col() { awk -F, -v name="$1" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == name) c = i; next } c { print $c }' "$results"; }
for c in scenario loss qos seed delay_ms jitter_ms loss_model clock mode strategy max_time run_kind \
         trajectory_fnv1a sim_time_s max_distortion; do
  head -1 "$results" | tr ',' '\n' | grep -qx "$c" || fail "results.csv lacks column $c"
done
rows=$(tail -n +2 "$results" | grep -c .)
[ "$rows" -eq 8 ] || fail "results.csv has $rows rows, expected 2 delays x 2 strategies x 2 seeds = 8"
[ "$(col exit_code | sort -u | tr '\n' ' ')" = "1 " ] ||
  fail "every run should end by max_time 20 s, not reached (exit 1): $(col exit_code | tr '\n' ' ')"
[ "$(col run_kind | sort -u | tr '\n' ' ')" = "in-process " ] || fail "run_kind: $(col run_kind | tr '\n' ' ')"
[ "$(col delay_ms | sort | uniq -c | awk '{print $1 "x" $2}' | tr '\n' ' ')" = "4x0 4x200 " ] ||
  fail "delay_ms column: $(col delay_ms | tr '\n' ' ')"
[ "$(col strategy | sort | uniq -c | awk '{print $1 "x" $2}' | tr '\n' ' ')" = "4xpaper 4xrouted " ] ||
  fail "strategy column: $(col strategy | tr '\n' ' ')"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "sim_time_s") c = i; next } $c > 20.001 { exit 1 }' "$results" ||
  fail "a run went past max_time 20 s: $(col sim_time_s | tr '\n' ' ')"

# the hash of each cell's trajectory, by its run directory's name
hash() { awk -F, -v dir="runs/$1" 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "trajectory_fnv1a") h = i; if ($i == "run_dir") d = i }; next }
                                    $d == dir { print $h }' "$results"; }
for s in paper routed; do
  a=$(hash "open_field-loss0-reliable-d0-$s-s1") b=$(hash "open_field-loss0-reliable-d200-$s-s1")
  [ -n "$a" ] && [ -n "$b" ] || fail "$s: no trajectory hash for a cell"
  [ "$a" != "$b" ] || fail "$s: delay 200 ms (simulated) gave the trajectory of delay 0: the axis was ignored"
  [ "$a" = "$(hash "open_field-loss0-reliable-d0-$s-s2")" ] || fail "$s: delay 0, seeds 1 and 2 should be the same run"
done
[ "$(hash open_field-loss0-reliable-d0-paper-s1)" != "$(hash open_field-loss0-reliable-d0-routed-s1)" ] ||
  fail "paper and routed gave the same trajectory: the strategy axis was ignored"
grep -q "delay_ms: 200" "$out/sweep/runs/open_field-loss0-reliable-d200-paper-s1/faults.yaml" ||
  fail "the delayed cell's faults.yaml lacks the delay"
grep -q "max_time: 20" "$out/sweep/runs/open_field-loss0-reliable-d200-paper-s1/cell_scenario.yaml" ||
  fail "the cell's scenario lacks max_time 20"

table="$out/sweep/table.md"
grep -q '| scenario | loss | qos | delay_ms | strategy | runs |' "$table" || fail "table.md header: $(grep '^| scen' "$table")"
[ "$(grep -c '^| open_field |' "$table")" -eq 4 ] || fail "table.md should have 4 cells"
grep -q '0 % (0/2) \[0, 66\]' "$table" || fail "table.md lacks the success rate with its Wilson interval"
for png in time_vs_delay_ms distortion_vs_delay_ms success_vs_delay_ms success_vs_loss; do
  [ -s "$out/sweep/$png.png" ] || fail "$png.png missing"
done

# --- any axis against any metric --------------------------------------------------------------
python=/usr/bin/python3
"$python" "$share/plot_sweep.py" "$out/sweep" --x delay_ms --y max_distortion --hue strategy --style band \
  --out "$out/custom.png" > /dev/null 2> "$out/plot.err" || fail "plot_sweep.py --x exited $?: $(cat "$out/plot.err")"
[ "$(head -c 8 "$out/custom.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || fail "custom.png is not a PNG"
[ "$(stat -c %s "$out/custom.png")" -gt 10000 ] || fail "custom.png is too small to hold a plot"
"$python" "$share/plot_sweep.py" "$out/sweep" --x strategy --y success_rate > /dev/null 2>&1 ||
  fail "plot_sweep.py --x strategy (a named axis) failed"
"$python" "$share/plot_sweep.py" "$out/sweep" --x delay --y time_to_goal > /dev/null 2> "$out/bad.err"
rc=$?
[ "$rc" -eq 2 ] || fail "an unknown --x: exit $rc, expected 2"
grep -q "unknown axis 'delay'" "$out/bad.err" || fail "an unknown --x: $(cat "$out/bad.err")"

[ "$failures" -eq 0 ] && echo "sweep over delay_ms x strategy x seeds: all checks passed"
exit $((failures > 0))
