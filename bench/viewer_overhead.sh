#!/usr/bin/env bash
# What a viewer costs a lockstep run: open_field with and without `herd view` attached and a
# client on its live stream (a Chromium page when Chromium and playwright-core are there, else
# curl on the Server-Sent Events), runs alternating; prints the median real-time factor of each
# and their ratio (target: with a viewer >= 90 % of without).
# --client blank: herd view and an empty Chromium page, to tell Chromium's own cost from the page's.
# --fps N: the page draws at most N frames a second (its ?fps=N; default 30).
# Usage: bench/viewer_overhead.sh [--build DIR] [--runs N] [--domain D] [--client chromium|curl|blank] [--fps N]
set -euo pipefail
cd "$(dirname "$0")/.."
build=build runs=3 domain=${HERD_DOMAIN:-0} client= fps=
while [ $# -gt 0 ]; do
  case $1 in
    --build) build=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --client) client=$2; shift 2 ;;
    --fps) fps=$2; shift 2 ;;
    *) echo "usage: $0 [--build DIR] [--runs N] [--domain D] [--client chromium|curl|blank] [--fps N]" >&2; exit 2 ;;
  esac
done
herd=$build/bin/herd
modules=$build/tests/browser/node_modules
[ -x "$herd" ] || { echo "$herd: missing: build first (scripts/build.sh)" >&2; exit 2; }
work=$(mktemp -d /tmp/herd-viewer-bench.XXXXXX)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; rm -rf "$work"; }
trap cleanup EXIT
if [ -z "$client" ]; then
  client=curl
  [ -x /usr/bin/chromium ] && [ -d "$modules/playwright-core" ] && command -v node >/dev/null && client=chromium
fi

rtf() { /usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["real_time_factor"])' "$1/summary.json"; }
run_once() {  # run_once DIR: one lockstep open_field run, its real-time factor
  "$herd" run scenarios/open_field.yaml --mode lockstep --domain "$domain" --out "$1" --no-plot >"$1.log" 2>&1 ||
    { echo "the run failed: $(tail -3 "$1.log")" >&2; exit 3; }
  rtf "$1"
}

without=() with=() shown=()
for i in $(seq "$runs"); do
  without+=("$(run_once "$work/without-$i")")

  # The runs take herd run's default transport, shared memory for open_field: the viewer joins it.
  "$herd" view --domain "$domain" --port 0 --transport shm >"$work/view-$i.log" 2>&1 &
  view=$!; pids+=("$view")
  for _ in $(seq 200); do grep -q "http://" "$work/view-$i.log" && break; sleep 0.05; done
  url=$(grep -o 'http://127.0.0.1:[0-9]*/' "$work/view-$i.log")
  if [ "$client" = chromium ] || [ "$client" = blank ]; then
    page=$url${fps:+?fps=$fps}
    [ "$client" = blank ] && page=about:blank
    node bench/viewer_client.mjs "$page" "$modules" >"$work/client-$i.log" 2>&1 &
    c=$!; pids+=("$c")
    for _ in $(seq 600); do grep -q ready "$work/client-$i.log" && break; sleep 0.05; done
    grep -q ready "$work/client-$i.log" || { echo "the Chromium client did not start: $(cat "$work/client-$i.log")" >&2; exit 3; }
    sleep 3  # Chromium's own start-up work settles, as when a person opens the page before a run
  else
    curl -sN "${url}api/events" >"$work/client-$i.log" &
    c=$!; pids+=("$c")
    sleep 0.5
  fi
  with+=("$(run_once "$work/with-$i")")
  kill "$c" 2>/dev/null || true; wait "$c" 2>/dev/null || true
  kill -INT "$view" 2>/dev/null || true; wait "$view" 2>/dev/null || true
  if [ "$client" = chromium ] || [ "$client" = blank ]; then
    n=$(grep -o 'shown [0-9]*' "$work/client-$i.log" | cut -d' ' -f2 || true)
    [ -n "$n" ] || { echo "the Chromium client failed: $(grep -m3 -iE "error|fail" "$work/client-$i.log")" >&2; n="?"; }
    shown+=("$n")
  else
    shown+=("$(grep -c '^event: state' "$work/client-$i.log" || true)")
  fi
done

median() { printf '%s\n' "$@" | sort -g | awk '{v[NR]=$1} END {print (NR % 2) ? v[(NR+1)/2] : (v[NR/2] + v[NR/2+1]) / 2}'; }
a=$(median "${without[@]}") b=$(median "${with[@]}")
echo "viewer overhead: open_field, lockstep, $runs runs each, domain $domain, client: $client${fps:+, page at $fps fps}"
echo "  real-time factor without a viewer: ${without[*]} (median $a)"
echo "  real-time factor with a viewer:    ${with[*]} (median $b)"
echo "  states the client was shown:       ${shown[*]}"
awk -v a="$a" -v b="$b" 'BEGIN { r = b / a; v = "missed"; if (r >= 0.9) v = "met"; printf "  ratio with / without: %.3f (target >= 0.90: %s)\n", r, v }'
