#!/usr/bin/env bash
# Runs a scenario with one emulated host per process: every herd process (the world, the sheepdog,
# each sheep) and, when asked, a Fast DDS discovery server gets a network namespace of its own with
# its own address, all joined by a bridge that lives in one more namespace. Nothing in the
# machine's own network namespace is created or changed: every link is created directly inside
# the namespaces, and the test subnet (10.231.0.0/24 unless HERD_NETNS_NET says otherwise) exists
# only there. Traffic is UDP only (HERD_TRANSPORT=udp, --udp: no shared memory).
#
# Usage: scripts/netns-cluster.sh SCENARIO [--loss P] [--discovery auto|simple|server|star]
#          [--qos reliable|best_effort] [--out DIR] [--domain N] [--build DIR]
#          [--deadline-ms MS] [--startup-timeout S] [--log-level LEVEL] [--secure] [--keys DIR]
#
#   --loss P          each process namespace drops a share P (0 <= P < 1) of the UDP datagrams
#                     leaving it (nftables, output hook, numgen random): both directions of every
#                     link see loss P. The discovery server's own namespace is left lossless.
#   --discovery M     the words of herd run --discovery:
#                     auto (default): as herd run picks it by size: star from 64 sheep, server from
#                     16, simple below (simple with --secure);
#                     simple ("multicast" is the same): Fast DDS simple discovery over 239.255.0.1;
#                     server: fast-discovery-server in its own namespace, every process gets
#                     ROS_DISCOVERY_SERVER=<its address>:11811;
#                     star: the world's namespace address is the hub (--hub <world>:7399, multicast
#                     off), and every process reads the endpoints from one static endpoint file
#                     (DIR/static_endpoints.xml, written once by herd-static-endpoints for the
#                     scenario and --qos; with --secure the endpoints are discovered instead).
#                     With server and star, multicast UDP leaving the process namespaces is dropped
#                     (and counted), so discovery can only go through the server or the hub.
#   --qos NAME        QoS set of the per-tick topics (default: $HERD_QOS, else as herd run picks it:
#                     reliable_large from 16 sheep, reliable below or from 16 sheep with --loss).
#   --out DIR         run directory (default runs/netns-<scenario>-<stamp>); logs in DIR/logs/.
#   --domain N        DDS domain (default: $HERD_DOMAIN, else 0).
#   --build DIR       build tree holding bin/herd* (default: build).
#   --deadline-ms MS  run a copy of the scenario (DIR/scenario.yaml) with simulation.deadline_ms
#                     set to MS (a fixed lockstep deadline). Without it, --loss asks the world to
#                     adapt its deadline to the round trip (herd-world --adaptive-deadline).
#   --secure          DDS Security: `herd keys` makes a keystore in DIR/keys and every process
#                     runs with its own identity (--keys), as on separate hosts.
#   --keys DIR        a keystore made by `herd keys` (implies --secure).
#
# Prints the world's summary (time to goal, round trips, loss measured vs set), exits with the
# world's status (0 goal, 1 not reached, 2 bad input, 3 runtime failure), and removes every
# namespace, link and nftables table it made, also on error or when interrupted.
# Exit 77 (skip) when not root, or when network namespaces / bridges / nftables are unavailable.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PYTHON=/usr/bin/python3
[ -x "$PYTHON" ] || PYTHON="$(command -v python3 || true)"
SKIP=77

usage() { sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; }
die() { echo "netns-cluster: $*" >&2; exit 2; }
skip() { echo "netns-cluster: SKIP: $*" >&2; exit "$SKIP"; }

# --- arguments ----------------------------------------------------------------------------------
SCENARIO="" LOSS="" DISCOVERY=auto QOS="${HERD_QOS:-}" OUT="" DOMAIN="${HERD_DOMAIN:-0}"
BUILD="$ROOT/build" STARTUP_TIMEOUT=60 LOG_LEVEL=info DEADLINE_MS="" SECURE=0 KEYS=""
while [ $# -gt 0 ]; do
  case "$1" in
    --loss) LOSS="${2:?--loss needs a value}"; shift 2 ;;
    --discovery) DISCOVERY="${2:?--discovery needs a value}"; shift 2 ;;
    --qos) QOS="${2:?--qos needs a value}"; shift 2 ;;
    --out) OUT="${2:?--out needs a value}"; shift 2 ;;
    --domain) DOMAIN="${2:?--domain needs a value}"; shift 2 ;;
    --build) BUILD="${2:?--build needs a value}"; shift 2 ;;
    --startup-timeout) STARTUP_TIMEOUT="${2:?--startup-timeout needs a value}"; shift 2 ;;
    --log-level) LOG_LEVEL="${2:?--log-level needs a value}"; shift 2 ;;
    --deadline-ms) DEADLINE_MS="${2:?--deadline-ms needs a value}"; shift 2 ;;
    --secure) SECURE=1; shift ;;
    --keys) KEYS="${2:?--keys needs a directory}"; SECURE=1; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *) [ -z "$SCENARIO" ] || die "one scenario only (got '$SCENARIO' and '$1')"; SCENARIO="$1"; shift ;;
  esac
done
[ -n "$SCENARIO" ] || { usage >&2; exit 2; }
[ -f "$SCENARIO" ] || die "$SCENARIO: no such file"
SCENARIO="$(cd "$(dirname "$SCENARIO")" && pwd)/$(basename "$SCENARIO")"
# One vocabulary with herd run --discovery: auto, simple (multicast), server or star; "multicast" is kept.
case "$DISCOVERY" in
  simple) DISCOVERY=multicast ;;
  auto|multicast|server|star) ;;
  *) die "--discovery: '$DISCOVERY' is not auto, simple, server or star" ;;
esac
[[ "$DOMAIN" =~ ^[0-9]+$ ]] && [ "$DOMAIN" -le 199 ] || die "--domain: '$DOMAIN' is not in [0, 199]"
[[ "$STARTUP_TIMEOUT" =~ ^[0-9]+([.][0-9]+)?$ ]] || die "--startup-timeout: '$STARTUP_TIMEOUT' is not a number"
[ -z "$DEADLINE_MS" ] || [[ "$DEADLINE_MS" =~ ^[0-9]+([.][0-9]+)?$ ]] ||
  die "--deadline-ms: '$DEADLINE_MS' is not a number of milliseconds"
LOSS_PERMILLE=0
if [ -n "$LOSS" ]; then
  [[ "$LOSS" =~ ^(0([.][0-9]*)?|[.][0-9]+)$ ]] || die "--loss: '$LOSS' is not a share in [0, 1)"
  LOSS_PERMILLE=$(awk -v p="$LOSS" 'BEGIN { printf "%d", p * 1000 + 0.5 }')
fi
case "$BUILD" in /*) ;; *) BUILD="$(pwd)/$BUILD" ;; esac
BIN="$BUILD/bin"
for b in herd herd-world herd-sheep herd-sheepdog herd-static-endpoints; do
  [ -x "$BIN/$b" ] || die "$BIN/$b: not built (scripts/build.sh, or --build DIR)"
done

# --- can we? ------------------------------------------------------------------------------------
[ "$(id -u)" -eq 0 ] || skip "needs root to create network namespaces (uid $(id -u))"
command -v ip >/dev/null 2>&1 || skip "no 'ip' command (iproute2)"
ip netns list >/dev/null 2>&1 || skip "'ip netns' does not work here"
# The sheep ids, from `herd check` (which also validates the scenario: exit 2 with its message).
CHECK="$("$BIN/herd" check "$SCENARIO" 2>&1)" || { echo "$CHECK" >&2; exit 2; }
mapfile -t SHEEP < <(sed -n 's/^ *sheep \([0-9][0-9]*\):.*/\1/p' <<<"$CHECK")
[ ${#SHEEP[@]} -gt 0 ] || die "$SCENARIO: herd check lists no sheep"
for id in "${SHEEP[@]}"; do [ "$id" -le 200 ] || die "sheep id $id: at most 200 sheep fit the test subnet"; done
NAME="$(sed -n "s/.*scenario '\\(.*\\)' is valid.*/\\1/p" <<<"$CHECK" | head -n 1)"

# auto: herd run's choice by size (herd/commands.hpp: kLargeFormationSheep 16, kStarSheep 64).
DISCOVERY_WHY="--discovery $DISCOVERY"
if [ "$DISCOVERY" = auto ]; then
  if [ "$SECURE" -eq 1 ]; then DISCOVERY=multicast DISCOVERY_WHY="auto, secure: no discovery server"
  elif [ ${#SHEEP[@]} -ge 64 ]; then DISCOVERY=star DISCOVERY_WHY="auto: ${#SHEEP[@]} >= 64 sheep"
  elif [ ${#SHEEP[@]} -ge 16 ]; then DISCOVERY=server DISCOVERY_WHY="auto: ${#SHEEP[@]} >= 16 sheep"
  else DISCOVERY=multicast DISCOVERY_WHY="auto: ${#SHEEP[@]} < 16 sheep"; fi
fi
# The QoS set by size, as herd run picks it (kLargeFormationSheep 16): reliable_large repairs a
# lost sample only at its 100 ms heartbeat, so a lossy run keeps reliable.
if [ -z "$QOS" ]; then
  if [ ${#SHEEP[@]} -ge 16 ] && [ "$LOSS_PERMILLE" -eq 0 ]; then QOS=reliable_large; else QOS=reliable; fi
fi
NEED_NFT=0
{ [ "$LOSS_PERMILLE" -gt 0 ] || [ "$DISCOVERY" = server ] || [ "$DISCOVERY" = star ]; } && NEED_NFT=1
[ "$NEED_NFT" -eq 0 ] || command -v nft >/dev/null 2>&1 ||
  skip "--loss / --discovery server|star need nftables (apt-get install nftables)"
if [ "$DISCOVERY" = server ]; then
  command -v fast-discovery-server >/dev/null 2>&1 ||
    skip "--discovery server needs fast-discovery-server (Debian package fastdds-tools)"
fi
[ -n "$NAME" ] || NAME="$(basename "$SCENARIO" .yaml)"
[ -n "$OUT" ] || OUT="$ROOT/runs/netns-$NAME-$(date +%Y%m%d-%H%M%S)"
case "$OUT" in /*) ;; *) OUT="$(pwd)/$OUT" ;; esac
mkdir -p "$OUT/logs"
LOGS="$OUT/logs"

# --secure: one identity per process (herd keys), each process given the keystore and reading
# only its own folder of it.
SECURE_ARGS=()
if [ "$SECURE" -eq 1 ]; then
  if [ -z "$KEYS" ]; then
    KEYS="$OUT/keys"
    "$BIN/herd" keys "$SCENARIO" --out "$KEYS" >"$LOGS/keys.log" 2>&1 || { cat "$LOGS/keys.log" >&2; exit 3; }
  fi
  [ -d "$KEYS" ] || die "--keys: $KEYS is not a directory"
  KEYS="$(cd "$KEYS" && pwd)"
  SECURE_ARGS=(--keys "$KEYS")
fi
# One run id for every process, so that none of them joins another run on the same domain.
RUN_ID="$(od -An -N8 -tx1 /dev/urandom | tr -d ' \n')"

# --deadline-ms: the scenario with simulation.deadline_ms set (the world announces this text).
if [ -n "$DEADLINE_MS" ]; then
  "$PYTHON" -c 'import yaml' 2>/dev/null || die "--deadline-ms needs python3-yaml (apt-get install python3-yaml)"
  "$PYTHON" - "$SCENARIO" "$OUT/scenario.yaml" "$DEADLINE_MS" <<'EOF' || die "--deadline-ms: cannot rewrite $SCENARIO"
import sys, yaml
doc = yaml.safe_load(open(sys.argv[1]))
doc.setdefault("simulation", {})["deadline_ms"] = float(sys.argv[3])
with open(sys.argv[2], "w") as f:
    f.write("# %s with simulation.deadline_ms = %s (scripts/netns-cluster.sh --deadline-ms)\n" % (sys.argv[1], sys.argv[3]))
    yaml.safe_dump(doc, f, sort_keys=False, default_flow_style=None)
EOF
  CHECK2="$("$BIN/herd" check "$OUT/scenario.yaml" 2>&1)" || { echo "$CHECK2" >&2; exit 2; }
  SCENARIO="$OUT/scenario.yaml"
fi
# Loss made by nftables is outside herd's fault plans: ask the world to adapt its deadline anyway,
# or most lossy ticks would wait the fixed second.
WORLD_EXTRA=()
[ "$LOSS_PERMILLE" -gt 0 ] && WORLD_EXTRA+=(--adaptive-deadline)

# --- the emulated network -----------------------------------------------------------------------
NET="${HERD_NETNS_NET:-10.231.0}"   # a /24 that exists only inside these namespaces
HUB_PORT=7399                       # the star's hub: below every domain's ports (7400 + 250 x domain)
[[ "$NET" =~ ^[0-9]+[.][0-9]+[.][0-9]+$ ]] || die "HERD_NETNS_NET: '$NET' is not three octets (a /24)"
P="herd$$"                          # unique per run: parallel runs never share a name
BR_NS="$P-br"
CREATED_NS=()                       # every namespace made, in order
declare -A NS_OF ADDR_OF PID_OF     # role -> namespace, address, pid
ROLES=()                            # roles with a namespace, in order
NFT_NS=()                           # namespaces holding our nft table
CLEANED=0
STATUS=3

cleanup() {
  [ "$CLEANED" -eq 0 ] || return 0
  CLEANED=1
  # A second signal (timeout sends TERM to the child and to its whole group) must not cut the
  # cleanup short: a large run's namespaces take seconds to remove.
  trap '' INT TERM
  set +e
  local ns pids i
  # Leftover processes first (TERM, then KILL after 3 s), then nft tables, links, namespaces.
  for ns in "${CREATED_NS[@]}"; do ip netns pids "$ns" 2>/dev/null | xargs -r kill -TERM 2>/dev/null; done
  for i in $(seq 30); do
    pids=""
    for ns in "${CREATED_NS[@]}"; do pids+="$(ip netns pids "$ns" 2>/dev/null)"; done
    [ -z "$pids" ] && break
    sleep 0.1
  done
  for ns in "${CREATED_NS[@]}"; do ip netns pids "$ns" 2>/dev/null | xargs -r kill -KILL 2>/dev/null; done
  wait 2>/dev/null
  for ns in "${NFT_NS[@]}"; do ip netns exec "$ns" nft delete table inet herd_net 2>/dev/null; done
  for i in "${ROLES[@]}"; do ip -n "${NS_OF[$i]}" link del eth0 2>/dev/null; done  # both veth ends
  [ ${#CREATED_NS[@]} -eq 0 ] || ip -n "$BR_NS" link del br0 2>/dev/null
  for (( i=${#CREATED_NS[@]}-1; i>=0; i-- )); do ip netns del "${CREATED_NS[$i]}" 2>/dev/null; done
  local left
  left="$(ip netns list 2>/dev/null | awk -v p="$P-" 'index($1, p) == 1 {print $1}')"
  [ -z "$left" ] || echo "netns-cluster: could not remove: $left" >&2
}
on_signal() { echo "netns-cluster: $1, stopping" >&2; STATUS=$2; exit "$2"; }
trap 'rc=$?; cleanup; exit $rc' EXIT
trap 'on_signal interrupted 130' INT
trap 'on_signal terminated 143' TERM

new_ns() {
  if [ -e "/run/netns/$1" ]; then die "namespace $1 exists already"; fi
  ip netns add "$1" 2>/dev/null || skip "cannot create network namespace $1"
  CREATED_NS+=("$1")
  ip -n "$1" link set lo up
}

# The switch: a bridge in a namespace of its own, multicast flooded to every port (no snooping).
new_ns "$BR_NS"
ip -n "$BR_NS" link add br0 type bridge mcast_snooping 0 2>/dev/null || skip "cannot create a bridge"
ip -n "$BR_NS" link set br0 up

# add_host ROLE ADDR: a namespace for ROLE, its veth eth0 plugged into the bridge (port v<ROLE>).
add_host() {
  local role=$1 addr=$2 ns="$P-$1"
  new_ns "$ns"
  ip -n "$BR_NS" link add "v$role" type veth peer name eth0 netns "$ns" ||
    skip "cannot create a veth pair"
  ip -n "$BR_NS" link set "v$role" master br0 up
  ip -n "$ns" addr add "$addr/24" dev eth0
  ip -n "$ns" link set eth0 up
  ip -n "$ns" route add 224.0.0.0/4 dev eth0
  NS_OF[$role]=$ns ADDR_OF[$role]=$addr
  ROLES+=("$role")
}

# add_rules ROLE: the nft table of a process namespace: counts the UDP datagrams leaving it,
# drops LOSS of them at random, and in server mode drops (and counts) multicast UDP.
add_rules() {
  local ns=${NS_OF[$1]}
  {
    echo "table inet herd_net {"
    echo "  chain out {"
    echo "    type filter hook output priority 0; policy accept;"
    echo "    meta l4proto udp counter comment \"udp_out\""
    [ "$LOSS_PERMILLE" -eq 0 ] ||
      echo "    meta l4proto udp numgen random mod 1000 < $LOSS_PERMILLE counter drop comment \"loss\""
    [ "$DISCOVERY" = multicast ] ||
      echo "    meta l4proto udp ip daddr 224.0.0.0/4 counter drop comment \"multicast\""
    echo "  }"
    echo "}"
  } | ip netns exec "$ns" nft -f - || skip "nftables does not work in a network namespace"
  NFT_NS+=("$ns")
}

[ "$DISCOVERY" != server ] || add_host ds "$NET.2"
add_host w "$NET.10"
add_host d "$NET.11"
for id in "${SHEEP[@]}"; do add_host "s$id" "$NET.$((20 + id))"; done
if [ "$NEED_NFT" -eq 1 ]; then
  for role in "${ROLES[@]}"; do [ "$role" = ds ] || add_rules "$role"; done
fi

# --- the processes ------------------------------------------------------------------------------
ENV_COMMON=(HERD_TRANSPORT=udp "HERD_DOMAIN=$DOMAIN" "HERD_QOS=$QOS")
DS_ENV=(-u ROS_DISCOVERY_SERVER)
if [ "$DISCOVERY" = server ]; then
  DS_ADDR="${ADDR_OF[ds]}:11811"
  ip netns exec "${NS_OF[ds]}" fast-discovery-server -i 0 -l "${ADDR_OF[ds]}" -p 11811 \
    >"$LOGS/discovery-server.log" 2>&1 &
  PID_OF[ds]=$!
  for i in $(seq 50); do  # until it listens (5 s)
    ip netns exec "${NS_OF[ds]}" ss -lunH 2>/dev/null | grep -q ":11811\b" && break
    kill -0 "${PID_OF[ds]}" 2>/dev/null || { cat "$LOGS/discovery-server.log" >&2; die "fast-discovery-server died"; }
    sleep 0.1
  done
  DS_ENV=("ROS_DISCOVERY_SERVER=$DS_ADDR")
fi
# The star: the world's participant listens at its namespace address, every other one announces
# itself there only; the endpoints come from one file, made here once for every process.
STAR_ARGS=()
if [ "$DISCOVERY" = star ]; then
  DS_ADDR="${ADDR_OF[w]}:$HUB_PORT"
  STAR_ARGS=(--hub "$DS_ADDR")
  if [ "$SECURE" -eq 0 ]; then
    "$BIN/herd-static-endpoints" --scenario "$SCENARIO" --qos "$QOS" --out "$OUT/static_endpoints.xml" \
      >"$LOGS/static-endpoints.log" 2>&1 || { cat "$LOGS/static-endpoints.log" >&2; exit 2; }
    STAR_ARGS+=(--discovery static --static-endpoints "$OUT/static_endpoints.xml")
  fi
fi

# start ROLE LOGNAME ARGV...: ARGV in ROLE's namespace, output to logs/LOGNAME.log.
start() {
  local role=$1 log=$2; shift 2
  ip netns exec "${NS_OF[$role]}" env "${DS_ENV[@]}" "${ENV_COMMON[@]}" "$@" \
    --udp --domain "$DOMAIN" --qos "$QOS" --log-level "$LOG_LEVEL" --run-id "$RUN_ID" "${SECURE_ARGS[@]}" \
    "${STAR_ARGS[@]}" \
    >"$LOGS/$log.log" 2>&1 &
  PID_OF[$role]=$!
}

echo "netns-cluster: $NAME, ${#SHEEP[@]} sheep, one namespace each (prefix $P-), subnet $NET.0/24"
echo "  discovery $DISCOVERY${DS_ADDR:+ ($DS_ADDR)} ($DISCOVERY_WHY), qos $QOS, domain $DOMAIN, UDP only," \
  "loss ${LOSS:-0} per datagram leaving each process"
echo "  world $NET.10, sheepdog $NET.11, sheep N $NET.(20+N); run directory $OUT"
[ "$SECURE" -eq 0 ] || echo "  DDS Security: every process with its own identity from $KEYS"

LAUNCH_MS=$(date +%s%3N)
start w world "$BIN/herd-world" --scenario "$SCENARIO" --out "$OUT" --startup-timeout "$STARTUP_TIMEOUT" "${WORLD_EXTRA[@]}"
start d sheepdog "$BIN/herd-sheepdog"
for id in "${SHEEP[@]}"; do start "s$id" "sheep-$id" "$BIN/herd-sheep" --id "$id"; done

# --- wait for the world -------------------------------------------------------------------------
set +e
wait "${PID_OF[w]}"
STATUS=$?
set -e
# The agents end when the world announces the end; give them 10 s, then cleanup kills them.
AGENT_FAIL=()
for role in "${ROLES[@]}"; do
  case "$role" in w|ds) continue ;; esac
  for i in $(seq 100); do kill -0 "${PID_OF[$role]}" 2>/dev/null || break; sleep 0.1; done
  if kill -0 "${PID_OF[$role]}" 2>/dev/null; then
    AGENT_FAIL+=("$role: still running 10 s after the world ended (killed)")
  else
    set +e; wait "${PID_OF[$role]}"; rc=$?; set -e
    [ "$rc" -eq 0 ] || AGENT_FAIL+=("$role: exit status $rc")
  fi
done

# nft counters: UDP datagrams leaving the process namespaces, dropped for loss, multicast dropped.
UDP_OUT=0 LOSS_DROPPED=0 MCAST_DROPPED=0
for ns in "${NFT_NS[@]}"; do
  while read -r what n; do
    case "$what" in
      udp_out) UDP_OUT=$((UDP_OUT + n)) ;;
      loss) LOSS_DROPPED=$((LOSS_DROPPED + n)) ;;
      multicast) MCAST_DROPPED=$((MCAST_DROPPED + n)) ;;
    esac
  done < <(ip netns exec "$ns" nft list table inet herd_net 2>/dev/null |
           sed -n 's/.*counter packets \([0-9]*\) .*comment "\([a-z_]*\)".*/\2 \1/p')
done

# The kernel's own UDP counters of every process namespace (receive errors: full socket buffers).
UDP_IN=0 UDP_INERR=0 UDP_RCVBUF=0 UDP_NOPORT=0
for role in "${ROLES[@]}"; do
  [ "$role" != ds ] || continue
  read -r a b c d < <(ip netns exec "${NS_OF[$role]}" awk '/^Udp:/ { n++; if (n == 1) for (i = 2; i <= NF; i++) k[i] = $i;
      else for (i = 2; i <= NF; i++) v[k[i]] = $i }
      END { print v["InDatagrams"]+0, v["InErrors"]+0, v["RcvbufErrors"]+0, v["NoPorts"]+0 }' /proc/net/snmp)
  UDP_IN=$((UDP_IN + a)) UDP_INERR=$((UDP_INERR + b)) UDP_RCVBUF=$((UDP_RCVBUF + c)) UDP_NOPORT=$((UDP_NOPORT + d))
done

# Discovery time: from the launch to the world's "all N agents present" line.
READY=""
stamp="$(sed -n 's/^\[\([0-9:.]*\)\] \[world\] \[info\] all [0-9]* agents present.*/\1/p' "$LOGS/world.log" | head -n 1)"
if [ -n "$stamp" ] && ready_ms=$(date -d "$(date -d "@$((LAUNCH_MS / 1000))" +%F) $stamp" +%s%3N 2>/dev/null); then
  READY=$(awk -v a="$LAUNCH_MS" -v b="$ready_ms" 'BEGIN { printf "%.2f", (b - a) / 1000 }')
fi

# Plot, when matplotlib is there (as herd run does); never fatal.
if [ -f "$OUT/trajectory.csv" ] && [ -f "$BUILD/share/herd/plot_run.py" ]; then
  "$PYTHON" "$BUILD/share/herd/plot_run.py" "$OUT" >"$LOGS/plot.log" 2>&1 || true
fi

# --- report -------------------------------------------------------------------------------------
echo
echo "== $NAME over network namespaces: world exit status $STATUS =="
if [ -f "$OUT/summary.json" ]; then
  LOSS_SET="${LOSS:-0}" DISCOVERY="$DISCOVERY" UDP_OUT="$UDP_OUT" LOSS_DROPPED="$LOSS_DROPPED" \
  MCAST_DROPPED="$MCAST_DROPPED" UDP_IN="$UDP_IN" UDP_INERR="$UDP_INERR" UDP_RCVBUF="$UDP_RCVBUF" \
  UDP_NOPORT="$UDP_NOPORT" READY="$READY" "$PYTHON" - "$OUT/summary.json" <<'EOF' || true
import json, os, sys
s = json.load(open(sys.argv[1]))
def g(*keys, d=None):
    v = s
    for k in keys:
        if not isinstance(v, dict) or k not in v:
            return d
        v = v[k]
    return v
def num(v, f="{:.2f}"):
    return f.format(v) if isinstance(v, (int, float)) else "n/a"
reached = g("reached_goal")
print("reached goal      {}   ({})".format("yes" if reached else "no", g("end_reason", d="?")))
if reached:
    print("time to goal      {} s simulated".format(num(g("sim_time_s"))))
else:
    print("simulated time    {} s, goal not reached".format(num(g("sim_time_s"))))
if os.environ.get("READY"):
    print("discovery         every agent present {} s after the launch ({})".format(
        os.environ["READY"], os.environ["DISCOVERY"]))
print("wall time         {} s, real-time factor {}".format(num(g("wall_time_s")), num(g("real_time_factor"), "{:.1f}")))
for key, label in (("rtt_us", "command rtt"), ("tick_rtt_us", "per-tick rtt")):
    r = g(key)
    if isinstance(r, dict):
        print("{:<17} p50 {} / p95 {} / p99 {} / max {} us".format(
            label, *(num(r.get(k), "{:.0f}") for k in ("p50", "p95", "p99", "max"))))
print("commands missed   {}   ticks {}".format(g("commands_missed", d="n/a"), g("ticks", d="n/a")))
loss_set = float(os.environ["LOSS_SET"])
for link in ("command", "observation"):
    l = g("links", link)
    if isinstance(l, dict):
        extra = ", late {}".format(l["late"]) if "late" in l else ""
        print("{:<17} sent {}, received {}, lost {}{}: loss {} (set {:.3f})".format(
            link + " link", l.get("sent"), l.get("received"), l.get("lost"), extra,
            num(l.get("loss_ratio"), "{:.3f}"), loss_set))
    elif loss_set > 0:
        print("{:<17} loss not reported (summary.json has no links.{})".format(link + " link", link))
udp, dropped, mcast = (int(os.environ[k]) for k in ("UDP_OUT", "LOSS_DROPPED", "MCAST_DROPPED"))
if udp:
    line = "network (nft)     {} UDP datagrams left the process namespaces".format(udp)
    if loss_set > 0:
        line += ", {} dropped for loss ({:.3f}, set {:.3f})".format(dropped, dropped / udp, loss_set)
    if os.environ["DISCOVERY"] in ("server", "star"):
        line += ", {} multicast dropped".format(mcast)
    print(line)
udp_in, in_err, rcvbuf, noport = (int(os.environ[k]) for k in ("UDP_IN", "UDP_INERR", "UDP_RCVBUF", "UDP_NOPORT"))
print("kernel udp        {} datagrams received by the process namespaces, {} receive errors ({} socket buffer full), "
      "{} to a closed port".format(udp_in, in_err, rcvbuf, noport))
EOF
  echo "summary           $OUT/summary.json"
else
  echo "no summary.json in $OUT (see $LOGS/world.log)"
  tail -n 5 "$LOGS/world.log" 2>/dev/null | sed 's/^/  world: /'
fi
for f in "${AGENT_FAIL[@]}"; do echo "agent $f"; done
echo "logs              $LOGS/"
exit "$STATUS"
