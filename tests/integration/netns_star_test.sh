#!/usr/bin/env bash
# ctest: the unicast star across network namespaces (scripts/netns-cluster.sh --discovery star):
#   1. open_field, star: the world's namespace address is the hub, the endpoints come from the
#      static endpoint file the script wrote, multicast leaving the namespaces is dropped: the run
#      reaches the goal and not one multicast datagram was sent;
#   2. open_field cut to 30 s simulated, star with --loss 0.2 --qos best_effort: a finished run
#      whose measured command loss is within 0.05 of 0.2;
#   3. 64 generated sheep, 5 s simulated, no --discovery or --qos: the script picks the star and
#      reliable_large by size (as herd run does) and every one of the 500 ticks is run.
# Every run must leave no namespace behind. Exit 77 (skipped, never passed) when network
# namespaces cannot be made here (not root, no `ip netns`, no bridge, no nftables).
# Usage: netns_star_test.sh SOURCE_DIR BUILD_DIR
set -uo pipefail

SRC="${1:?usage: netns_star_test.sh SOURCE_DIR BUILD_DIR}"
BUILD="${2:?usage: netns_star_test.sh SOURCE_DIR BUILD_DIR}"

# shellcheck source=netns_lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/netns_lib.sh"
netns_setup netns-star

SCEN="$SRC/scenarios/open_field.yaml"

# star_header NAME: the run's own description names the star and its hub, the world's address.
star_header() {
  grep -q "discovery star (10\.231\.0\.10:7399)" "$WORK/$1.out" ||
    fail "$1: netns-cluster.sh did not run the star around the world's address"
}

cluster star 150 "$SCEN" --discovery star --domain 85
[ "$RC" -eq 0 ] || fail "star: exit status $RC, expected 0 (goal reached)"
check_summary star 'get("reached_goal") is True' "the goal was not reached"
star_header star
grep -q "<staticdiscovery>" "$WORK/star/static_endpoints.xml" 2>/dev/null ||
  fail "star: no static endpoint file in the run directory"
grep -q ", 0 multicast dropped" "$WORK/star.out" ||
  fail "star: multicast datagrams were sent (the star sends none): $(grep -m1 'network (nft)' "$WORK/star.out")"

sed 's/^simulation:.*/simulation: {dt: 0.01, max_time: 30, mode: lockstep}/' "$SCEN" >"$WORK/open_field_30s.yaml"
cluster star-loss 240 "$WORK/open_field_30s.yaml" --discovery star --loss 0.2 --qos best_effort --domain 86
case "$RC" in 0|1) ;; *) fail "star-loss: exit status $RC, expected 0 or 1 (a finished run)" ;; esac
star_header star-loss
check_summary star-loss 'abs(get("links", "command", "loss_ratio") - 0.2) <= 0.05' \
  "measured command loss not within 0.05 of 0.2 (or not reported)"

"$BUILD/bin/herd" generate --sheep 64 --out "$WORK/sheep64.yaml" >/dev/null ||
  { fail "herd generate --sheep 64 failed"; exit 1; }
sed -i 's/^simulation:.*/simulation: {dt: 0.01, max_time: 5, mode: lockstep}/' "$WORK/sheep64.yaml"
cluster auto64 240 "$WORK/sheep64.yaml" --domain 85
case "$RC" in 0|1) ;; *) fail "auto64: exit status $RC, expected 0 or 1 (a finished run)" ;; esac
grep -q "(auto: 64 >= 64 sheep)" "$WORK/auto64.out" || fail "auto64: auto did not pick the star for 64 sheep"
grep -q "qos reliable_large," "$WORK/auto64.out" || fail "auto64: the QoS set is not herd run's reliable_large"
star_header auto64
check_summary auto64 'get("ticks") == 500' "not every tick of the 5 s was run"
grep -q "^agent " "$WORK/auto64.out" && fail "auto64: $(grep -m1 '^agent ' "$WORK/auto64.out")"

echo
if [ "$FAILED" -ne 0 ]; then echo "netns star test: FAILED"; exit 1; fi
echo "netns star test: passed"
