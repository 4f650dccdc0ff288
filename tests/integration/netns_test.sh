#!/usr/bin/env bash
# ctest: open_field with one network namespace per process (scripts/netns-cluster.sh), UDP only:
#   1. multicast discovery, reliable QoS: reaches the goal;
#   2. a Fast DDS discovery server (multicast dropped): reaches the goal;
#   3. --loss 0.2 --qos best_effort on open_field cut to 30 s simulated: a summary is written and
#      the world's measured command loss (links.command.loss_ratio) is within 0.05 of 0.2 (the run
#      may or may not reach the goal).
# Every run must leave no namespace behind. Exit 77 (skipped, never passed) when network
# namespaces cannot be made here (not root, no `ip netns`, no bridge, no nftables).
# Usage: netns_test.sh SOURCE_DIR BUILD_DIR
set -uo pipefail

SRC="${1:?usage: netns_test.sh SOURCE_DIR BUILD_DIR}"
BUILD="${2:?usage: netns_test.sh SOURCE_DIR BUILD_DIR}"
CLUSTER="$SRC/scripts/netns-cluster.sh"
PYTHON=/usr/bin/python3
[ -x "$PYTHON" ] || PYTHON="$(command -v python3)"

skip() { echo "SKIP: $*"; exit 77; }
[ "$(id -u)" -eq 0 ] || skip "network namespaces need root (uid $(id -u))"
command -v ip >/dev/null 2>&1 || skip "no 'ip' command (iproute2)"
probe="herdt$$-probe"
ip netns add "$probe" 2>/dev/null || skip "cannot create a network namespace ('ip netns add' failed)"
ip netns del "$probe"
command -v nft >/dev/null 2>&1 || skip "nftables (nft) is not installed: the loss and discovery-server runs need it"

WORK="$BUILD/test-runs/netns"
rm -rf "$WORK"
mkdir -p "$WORK"

FAILED=0
fail() { echo "FAIL: $*"; FAILED=1; }

# cluster NAME TIMEOUT ARGS...: one run into $WORK/NAME; sets RC. Exits 77 when the script skips.
cluster() {
  local name=$1 limit=$2; shift 2
  echo
  echo "=== $name: netns-cluster.sh $* ==="
  # TERM (not KILL) at the limit, so the script's trap removes its namespaces.
  timeout -s TERM -k 20 "$limit" "$CLUSTER" "$@" --build "$BUILD" --out "$WORK/$name" \
    2>&1 | tee "$WORK/$name.out"
  RC=${PIPESTATUS[0]}
  if [ "$RC" -eq 77 ]; then
    [ "$FAILED" -eq 0 ] || { fail "$name: skipped after earlier failures"; exit 1; }
    skip "netns-cluster.sh skipped: $(grep -m1 SKIP "$WORK/$name.out")"
  fi
  [ "$RC" -ne 124 ] || fail "$name: still running after $limit s (stopped)"
  local prefix
  prefix="$(sed -n 's/.*(prefix \(herd[0-9]*-\)).*/\1/p' "$WORK/$name.out" | head -n 1)"
  if [ -n "$prefix" ] && ip netns list | awk '{print $1}' | grep -q "^$prefix"; then
    fail "$name: namespaces left behind: $(ip netns list | awk '{print $1}' | grep "^$prefix" | tr '\n' ' ')"
  fi
}

# check_summary NAME PYTHON-CONDITION MESSAGE: evaluates the condition on summary.json (as s).
check_summary() {
  local name=$1 cond=$2 msg=$3 file="$WORK/$1/summary.json"
  [ -f "$file" ] || { fail "$name: no summary.json"; return; }
  "$PYTHON" - "$file" "$cond" <<'EOF' || fail "$name: $msg"
import json, sys
s = json.load(open(sys.argv[1]))
def get(*keys):
    v = s
    for k in keys:
        if not isinstance(v, dict) or k not in v:
            sys.exit("summary.json has no " + ".".join(keys))
        v = v[k]
    return v
ok = eval(sys.argv[2])
if not ok:
    sys.exit(1)
EOF
}

SCEN="$SRC/scenarios/open_field.yaml"

cluster multicast 150 "$SCEN" --discovery multicast --domain 60
[ "$RC" -eq 0 ] || fail "multicast: exit status $RC, expected 0 (goal reached)"
check_summary multicast 'get("reached_goal") is True' "the goal was not reached"

cluster server 150 "$SCEN" --discovery server --domain 61
[ "$RC" -eq 0 ] || fail "server: exit status $RC, expected 0 (goal reached)"
check_summary server 'get("reached_goal") is True' "the goal was not reached"

# open_field, cut to 30 s simulated (3000 ticks: about 15000 commands, plenty for the ratio). The
# script asks the world for its adaptive deadline when --loss is set, so lossy ticks do not wait
# the fixed second. A command later than the deadline is counted late, not lost: the ratio does
# not depend on the deadline.
sed 's/^simulation:.*/simulation: {dt: 0.01, max_time: 30, mode: lockstep}/' "$SCEN" \
  >"$WORK/open_field_30s.yaml"
cluster loss 240 "$WORK/open_field_30s.yaml" --loss 0.2 --qos best_effort --domain 62
case "$RC" in 0|1) ;; *) fail "loss: exit status $RC, expected 0 or 1 (a finished run)" ;; esac
check_summary loss 'abs(get("links", "command", "loss_ratio") - 0.2) <= 0.05' \
  "measured command loss not within 0.05 of 0.2 (or not reported)"
[ -f "$WORK/loss/summary.json" ] && "$PYTHON" -c '
import json, sys
s = json.load(open(sys.argv[1]))
l = s.get("links", {})
print("loss run: command loss_ratio %s, observation loss_ratio %s (set 0.2)" % (
    l.get("command", {}).get("loss_ratio"), l.get("observation", {}).get("loss_ratio")))' "$WORK/loss/summary.json"

echo
if [ "$FAILED" -ne 0 ]; then echo "netns test: FAILED"; exit 1; fi
echo "netns test: passed"
