#!/usr/bin/env bash
# What DDS Security costs: open_field in lockstep, once plain and once with --secure (PKI-DH,
# Access-Permissions, AES-GCM-GMAC; RTPS messages signed, observations encrypted), printed side by
# side: per-tick round trip, per-agent command round trip, real-time factor, startup. Target:
# secure real-time factor >= 0.5 x plain. scripts/bench.sh calls it.
#
# Usage: bench/secure_overhead.sh [--build DIR] [--domain N] [--scenario FILE]
#   --domain N  the plain run's DDS domain, N+1 the secure one's (default: free ones, as herd run
#               picks them; HERD_DOMAIN_RANGE bounds the choice)
# Exit status: 0 target met, 1 missed, 3 a run did not reach its goal.
set -euo pipefail

. "$(dirname "${BASH_SOURCE[0]}")/common.sh"
BUILD="$ROOT/build" DOMAIN="" SCENARIO="$ROOT/scenarios/open_field.yaml"
while [ $# -gt 0 ]; do
  case "$1" in
    --build) BUILD="${2:?--build needs a directory}"; shift 2 ;;
    --domain) DOMAIN="${2:?--domain needs a number}"; shift 2 ;;
    --scenario) SCENARIO="${2:?--scenario needs a file}"; shift 2 ;;
    -h|--help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;;
    *) echo "secure_overhead: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
need_herd secure_overhead "$BUILD"
scratch_out secure-overhead

# run NAME [herd run flags...]
run() {
  local name=$1; shift
  local domain_args=()
  [ -z "$DOMAIN" ] || domain_args=(--domain "$DOMAIN")
  if ! "$HERD" run "$SCENARIO" --mode lockstep --no-plot --out "$OUT/$name" "${domain_args[@]}" "$@" \
       >"$OUT/$name.log" 2>&1; then
    echo "secure_overhead: the $name run failed:" >&2
    tail -n 5 "$OUT/$name.log" >&2
    exit 3
  fi
  [ -z "$DOMAIN" ] || DOMAIN=$((DOMAIN + 1))
}
echo "== DDS Security overhead: $(basename "$SCENARIO") lockstep, plain then --secure =="
echo "load      $(cut -d' ' -f1-3 /proc/loadavg) (1/5/15 min; other work on the machine skews both runs)"
run plain
run secure --secure

"$PYTHON" - "$OUT/plain/summary.json" "$OUT/secure/summary.json" <<'PY'
import json, sys
plain, secure = (json.load(open(f)) for f in sys.argv[1:3])
def p(s, key, q):
    return s.get(key, {}).get(q, float("nan"))
rows = [
    ("per-tick round trip p50 (us)", p(plain, "tick_rtt_us", "p50"), p(secure, "tick_rtt_us", "p50")),
    ("per-tick round trip p99 (us)", p(plain, "tick_rtt_us", "p99"), p(secure, "tick_rtt_us", "p99")),
    ("command round trip p50 (us)", p(plain, "rtt_us", "p50"), p(secure, "rtt_us", "p50")),
    ("command round trip p99 (us)", p(plain, "rtt_us", "p99"), p(secure, "rtt_us", "p99")),
    ("real-time factor", plain["real_time_factor"], secure["real_time_factor"]),
    ("startup (s)", plain["startup_s"], secure["startup_s"]),
]
print("{:<30} {:>10} {:>10} {:>8}".format("", "plain", "secure", "ratio"))
for name, a, b in rows:
    print("{:<30} {:>10.1f} {:>10.1f} {:>8.2f}".format(name, a, b, b / a if a else float("nan")))
same = open(sys.argv[1].replace("summary.json", "trajectory.csv")).read() == \
       open(sys.argv[2].replace("summary.json", "trajectory.csv")).read()
print("trajectory.csv identical: {}".format("yes" if same else "NO"))
ratio = secure["real_time_factor"] / plain["real_time_factor"]
met = ratio >= 0.5
print("target    secure real-time factor >= 0.5 x plain: {:.2f} x, {}".format(ratio, "met" if met else "MISSED"))
sys.exit(0 if met else 1)
PY
