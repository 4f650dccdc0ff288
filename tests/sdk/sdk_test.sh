#!/bin/bash
# The C++ SDK end to end: herd installed into a prefix, examples/cpp configured and built
# against it as a fresh CMake project, then open_field with the example's sheep as sheep 4 (a
# follower) and, separately, as sheep 1 (a coleader), each through `herd run --external`.
# Sheep 4 runs with no HERD_PROFILES at all: an agent built against the installed package finds
# the package's QoS profiles by itself.
# The example composes herd's own law primitives, so the lockstep arithmetic is the same: each
# run must reach the goal with the all-herd run's trajectory byte for byte (and so its time,
# which is also checked within 0.5 %), and latency.csv must hold the external sheep's round trips.
#
# Usage: sdk_test.sh SOURCE_DIR BUILD_DIR DOMAIN_BASE   (uses DOMAIN_BASE .. DOMAIN_BASE+2)
set -u
src=$1 build=$2 base=$3
out="$build/test-runs/sdk"
prefix="$out/prefix"
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }
PYTHON=/usr/bin/python3
[ -x "$PYTHON" ] || PYTHON="$(command -v python3)"

rm -rf "$out"
mkdir -p "$out"

# --- install, and a fresh project against the prefix ------------------------------------------
cmake --install "$build" --prefix "$prefix" > "$out/install.log" 2>&1 || { cat "$out/install.log" >&2; echo "FAIL: cmake --install"; exit 1; }
for f in include/herd/agent.hpp include/herd_msgs/herdPubSubTypes.h share/herd/herd_profiles.xml \
         share/herd/idl/herd.idl lib/cmake/herd/herdConfig.cmake; do
  [ -f "$prefix/$f" ] || fail "the prefix lacks $f"
done
launcher=()
command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$src/examples/cpp" -B "$out/example" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      "${launcher[@]}" > "$out/example-configure.log" 2>&1 || { cat "$out/example-configure.log" >&2; echo "FAIL: configure examples/cpp"; exit 1; }
cmake --build "$out/example" -j2 > "$out/example-build.log" 2>&1 || { cat "$out/example-build.log" >&2; echo "FAIL: build examples/cpp"; exit 1; }
sheep="$out/example/my-sheep"
[ -x "$sheep" ] || { echo "FAIL: no $sheep"; exit 1; }

# --- the all-herd reference -------------------------------------------------------------------
herd="$build/bin/herd"
scenario="$src/scenarios/open_field.yaml"
"$herd" run "$scenario" --out "$out/all-herd" --domain "$base" --no-plot --transport udp > "$out/all-herd.log" 2>&1 ||
  { cat "$out/all-herd.log" >&2; echo "FAIL: the all-herd run"; exit 1; }

# One run with sheep ID as the example's: herd run prints herd-sheep's line, whose binary the
# test swaps for the example's (same flags); the environment and flags stay as printed.
external_run() {
  local id=$1 domain=$2 dir="$out/external-$1"
  "$herd" run "$scenario" --out "$dir" --domain "$domain" --no-plot --external "sheep-$id" > "$dir.log" 2>&1 &
  local run_pid=$!
  local line="" k
  for k in $(seq 1 600); do
    line=$(grep -m1 "^external sheep-$id: " "$dir.log" 2>/dev/null | sed "s/^external sheep-$id: //")
    [ -n "$line" ] && break
    sleep 0.1
  done
  [ -n "$line" ] || { fail "sheep $id: herd run printed no command"; cat "$dir.log" >&2; kill "$run_pid"; wait "$run_pid"; return; }
  line="${line/$build\/bin\/herd-sheep/$sheep}"
  # Sheep 4 goes without the printed HERD_PROFILES: the installed package names its profiles.
  if [ "$id" = 4 ]; then
    line=$(printf '%s' "$line" | sed 's/HERD_PROFILES=[^ ]* //')
    case "$line" in *HERD_PROFILES*) fail "sheep 4: HERD_PROFILES still in the line: $line" ;; esac
  fi
  case "$line" in *"$sheep"*) ;; *) fail "sheep $id: the printed line does not start $build/bin/herd-sheep: $line" ;; esac
  (cd / && env -u HERD_PROFILES bash -c "$line") > "$dir.sheep.log" 2>&1 &
  local sheep_pid=$!
  wait "$run_pid"; local rc=$?
  wait "$sheep_pid"; local sheep_rc=$?
  [ "$rc" -eq 0 ] || { fail "sheep $id: herd run exited $rc"; tail -20 "$dir.log" >&2; }
  [ "$sheep_rc" -eq 0 ] || { fail "sheep $id: my-sheep exited $sheep_rc"; tail -20 "$dir.sheep.log" >&2; }
  grep -q "its own law" "$dir.sheep.log" || fail "sheep $id: my-sheep did not run its own law"
  cmp -s "$out/all-herd/trajectory.csv" "$dir/trajectory.csv" ||
    fail "sheep $id: trajectory.csv differs from the all-herd run's"
  "$PYTHON" - "$out/all-herd/summary.json" "$dir/summary.json" "$dir/latency.csv" "sheep-$id" <<'PY' || fail "sheep $id: summary or latency.csv"
import csv, json, sys
ref, ext = (json.load(open(p)) for p in sys.argv[1:3])
agent = sys.argv[4]
ok = True
def check(cond, what):
    global ok
    if not cond:
        print("  " + what, file=sys.stderr); ok = False
check(ext["reached_goal"], "the goal was not reached")
check(abs(ext["sim_time_s"] - ref["sim_time_s"]) <= 0.005 * ref["sim_time_s"],
      f"time {ext['sim_time_s']} s against {ref['sim_time_s']} s: more than 0.5 % apart")
check(ext.get("external_agents") == [agent], f"external_agents: {ext.get('external_agents')}")
rows = [r for r in csv.DictReader(open(sys.argv[3])) if r["agent"] == agent and r["status"] == "ok"]
check(len(rows) > 100 and all(float(r["rtt_us"]) > 0 for r in rows), f"{len(rows)} round trips of {agent} in latency.csv")
print(f"{agent}: {ext['sim_time_s']:.2f} s simulated (all-herd {ref['sim_time_s']:.2f} s), "
      f"{len(rows)} round trips, real-time factor {ext['real_time_factor']:.1f} (all-herd {ref['real_time_factor']:.1f})")
sys.exit(0 if ok else 1)
PY
}

external_run 4 $((base + 1))  # a follower
external_run 1 $((base + 2))  # a coleader

if [ "$failures" -gt 0 ]; then echo "$failures failure(s)"; exit 1; fi
echo "PASS"
