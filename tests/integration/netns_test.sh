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

# shellcheck source=netns_lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/netns_lib.sh"
netns_setup netns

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
