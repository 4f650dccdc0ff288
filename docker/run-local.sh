#!/usr/bin/env bash
# Runs a scenario with one container per process on one machine: the world, the sheepdog, each
# sheep and, with --discovery server, a Fast DDS discovery server, all from the one herd image on a
# container network of their own, UDP only. The scenario is mounted read-only, the run directory
# is mounted for the world's outputs, and every container's output is kept in DIR/logs/.
#
# Usage: docker/run-local.sh SCENARIO [--discovery simple|server] [--engine podman|docker]
#          [--out DIR] [--domain N] [--image NAME] [--startup-timeout S] [--no-build]
#        docker/run-local.sh --build-only [--engine podman|docker] [--image NAME]
#
#   --discovery M        simple (default; "multicast" is the same): Fast DDS simple discovery on the network;
#                        server: a fast-discovery-server container, and every process gets
#                        ROS_DISCOVERY_SERVER=<its address>:11811 (no multicast discovery then).
#   --engine E           podman (default when installed) or docker.
#   --out DIR            run directory (default runs/containers-<scenario>-<stamp>).
#   --domain N           DDS domain (default: $HERD_DOMAIN, else 0).
#   --image NAME         image (default: $HERD_IMAGE, else herd:latest).
#   --startup-timeout S  how long the world waits for every agent and each agent for the world
#                        (default 120 s).
#   --no-build           use the image as it is (by default it is built from docker/Dockerfile,
#                        which reuses every cached layer: a rebuild without changes takes seconds).
#   --build-only         build the image and exit (0 built, 3 build failed); the build's log goes
#                        to DIR/image-build.log (--out DIR, default runs/).
#
# Exits with the world's status, as `herd run` does: 0 goal reached, 1 not reached, 2 bad input,
# 3 runtime failure (an agent died, a container or the image build failed, a stop signal). Every
# container and the network it made are removed on the way out, also on error or when interrupted;
# their names start with the prefix it prints (herd-rl<pid>-).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PYTHON=/usr/bin/python3
[ -x "$PYTHON" ] || PYTHON="$(command -v python3 || true)"
PREFIX="herd-rl$$"

usage() { sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; }
die() { echo "run-local: $*" >&2; exit 2; }
fail() { echo "run-local: $*" >&2; exit 3; }
say() { echo "run-local: $*"; }

# --- arguments ----------------------------------------------------------------------------------
SCENARIO="" DISCOVERY=multicast ENGINE="" OUT="" DOMAIN="${HERD_DOMAIN:-0}" IMAGE="${HERD_IMAGE:-herd:latest}"
STARTUP_TIMEOUT=120 BUILD=1 BUILD_ONLY=0
while [ $# -gt 0 ]; do
  case "$1" in
    --discovery) DISCOVERY="${2:?--discovery needs a value}"; shift 2 ;;
    --engine) ENGINE="${2:?--engine needs a value}"; shift 2 ;;
    --out) OUT="${2:?--out needs a value}"; shift 2 ;;
    --domain) DOMAIN="${2:?--domain needs a value}"; shift 2 ;;
    --image) IMAGE="${2:?--image needs a value}"; shift 2 ;;
    --startup-timeout) STARTUP_TIMEOUT="${2:?--startup-timeout needs a value}"; shift 2 ;;
    --no-build) BUILD=0; shift ;;
    --build-only) BUILD_ONLY=1; shift ;;
    -h|--help) usage; exit 0 ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *) [ -z "$SCENARIO" ] || die "one scenario only (got '$SCENARIO' and '$1')"; SCENARIO="$1"; shift ;;
  esac
done
if [ -z "$ENGINE" ]; then
  if command -v podman >/dev/null 2>&1; then ENGINE=podman; else ENGINE=docker; fi
fi
case "$ENGINE" in podman|docker) ;; *) die "--engine: '$ENGINE' is not podman or docker" ;; esac
command -v "$ENGINE" >/dev/null 2>&1 || fail "$ENGINE is not installed (scripts/container-host-setup.sh installs podman)"
# One vocabulary with herd run --discovery: simple (multicast) or server; "multicast" is kept.
case "$DISCOVERY" in simple) DISCOVERY=multicast ;; multicast|server) ;; *) die "--discovery: '$DISCOVERY' is not simple or server" ;; esac
[[ "$DOMAIN" =~ ^[0-9]+$ ]] && [ "$DOMAIN" -le 199 ] || die "--domain: '$DOMAIN' is not in [0, 199]"
[[ "$STARTUP_TIMEOUT" =~ ^[0-9]+$ ]] || die "--startup-timeout: '$STARTUP_TIMEOUT' is not a whole number of seconds"

# --- the image: docker/Dockerfile with every layer the engine has cached --------------------------
build_image() {
  local log=$1 pull=()
  [ "$ENGINE" = docker ] || pull=(--pull=never)  # no registry: FROM resolves to the local base image
  mkdir -p "$(dirname "$log")"
  say "building $IMAGE from docker/Dockerfile with $ENGINE (cached layers are reused; log: $log)"
  local start=$SECONDS rc
  # Only the step lines on the terminal; the whole output in the log.
  { "$ENGINE" build "${pull[@]}" -f "$ROOT/docker/Dockerfile" -t "$IMAGE" "$ROOT" 2>&1; echo $? >"$log.rc"; } |
    tee "$log" | grep --line-buffered -E '^(\[[0-9/]+\] )?STEP|^#[0-9]+ \[' | sed -u 's/^/  /' || true
  rc="$(cat "$log.rc" 2>/dev/null || echo 1)"
  rm -f "$log.rc"
  [ "$rc" -eq 0 ] || { tail -n 15 "$log" >&2; fail "the image build failed (log: $log)"; }
  say "image $IMAGE ready in $((SECONDS - start)) s ($(grep -c -- '--> Using cache\|CACHED' "$log") cached steps)"
}
if [ "$BUILD_ONLY" -eq 1 ]; then
  [ -z "$SCENARIO" ] || die "--build-only takes no scenario"
  build_image "${OUT:-$ROOT/runs}/image-build.log"
  exit 0
fi
[ -n "$SCENARIO" ] || { usage >&2; exit 2; }
[ -f "$SCENARIO" ] || die "$SCENARIO: no such file"
SCENARIO="$(cd "$(dirname "$SCENARIO")" && pwd)/$(basename "$SCENARIO")"
INFO="$("$ROOT/scripts/scenario-sheep.sh" "$SCENARIO")" || exit 2
NAME="$(sed -n 1p <<<"$INFO")"
read -r -a IDS <<<"$(sed -n 2p <<<"$INFO")"
[ -n "$OUT" ] || OUT="$ROOT/runs/containers-$NAME-$(date +%Y%m%d-%H%M%S)"
mkdir -p "$OUT/logs" || fail "cannot create $OUT"
OUT="$(cd "$OUT" && pwd)"

if [ "$BUILD" -eq 1 ]; then
  build_image "$OUT/logs/image-build.log"
else
  "$ENGINE" image inspect "$IMAGE" >/dev/null 2>&1 || fail "no image $IMAGE (run without --no-build)"
fi

# --- containers, and their removal on every way out ------------------------------------------------
NET="$PREFIX-net"
CONTAINERS=()
AGENTS=()
cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  [ -z "${LOGS_PID:-}" ] || kill "$LOGS_PID" 2>/dev/null || true
  if [ ${#CONTAINERS[@]} -gt 0 ]; then
    for c in "${CONTAINERS[@]}"; do  # every container's output, as herd run keeps logs/*.log
      "$ENGINE" logs "$c" >"$OUT/logs/${c#"$PREFIX"-}.log" 2>&1 || true
    done
    "$ENGINE" rm -f "${CONTAINERS[@]}" >/dev/null 2>&1 || true
  fi
  # Anything with this run's label that was being created when a signal came.
  "$ENGINE" ps -aq --filter "label=herd.run=$PREFIX" 2>/dev/null | xargs -r "$ENGINE" rm -f >/dev/null 2>&1 || true
  "$ENGINE" network rm "$NET" >/dev/null 2>&1 || true
  exit "$rc"
}
trap cleanup EXIT
trap 'echo "run-local: stopped by a signal" >&2; exit 3' INT TERM

say "$NAME: world, sheepdog, ${#IDS[@]} sheep$( [ "$DISCOVERY" = server ] && echo ", discovery server") on $ENGINE network $NET, domain $DOMAIN (prefix $PREFIX-)"
"$ENGINE" network create --label "herd.run=$PREFIX" "$NET" >/dev/null || fail "cannot create the network $NET"

# start ROLE ARGS...: one detached container $PREFIX-ROLE on the network.
ENVS=(-e "HERD_DOMAIN=$DOMAIN" -e HERD_TRANSPORT=udp)
start() {
  local role=$1; shift
  local err
  CONTAINERS+=("$PREFIX-$role")
  err="$("$ENGINE" run -d --init --name "$PREFIX-$role" --label "herd.run=$PREFIX" --network "$NET" \
           "${ENVS[@]}" "$@" 2>&1 >/dev/null)" || { echo "$err" >&2; fail "cannot start the $role container"; }
  # conmon's complaint on hosts without /dev/log is noise.
  [ -z "$err" ] || grep -v "failed to connect to syslog" <<<"$err" >&2 || true
}
if [ "$DISCOVERY" = server ]; then
  start discovery "$IMAGE" fast-discovery-server -i 0 -l 0.0.0.0 -p 11811
  ADDR="$("$ENGINE" inspect -f '{{range .NetworkSettings.Networks}}{{.IPAddress}}{{end}}' "$PREFIX-discovery")"
  [ -n "$ADDR" ] || fail "the discovery server has no address on $NET"
  ENVS+=(-e "ROS_DISCOVERY_SERVER=$ADDR:11811")
fi
start sheepdog "$IMAGE" herd-sheepdog --udp --wait "$STARTUP_TIMEOUT"
AGENTS+=("$PREFIX-sheepdog")
for id in "${IDS[@]}"; do
  start "sheep-$id" "$IMAGE" herd-sheep --id "$id" --udp --wait "$STARTUP_TIMEOUT"
  AGENTS+=("$PREFIX-sheep-$id")
done
# The scenario at its own path, so that the world's messages about it name the file the user gave.
IN_SCENARIO="$SCENARIO"
[[ "$SCENARIO" != *:* ]] || IN_SCENARIO=/herd/scenario.yaml
start world -v "$SCENARIO:$IN_SCENARIO:ro" -v "$OUT:/herd/run" "$IMAGE" \
  herd-world --scenario "$IN_SCENARIO" --out /herd/run --udp --startup-timeout "$STARTUP_TIMEOUT"
"$ENGINE" logs -f "$PREFIX-world" 2>&1 | sed -u 's/^/  world | /' &
LOGS_PID=$!

# --- supervision: the world's end, or an agent that dies first (herd run's rule) ------------------
# One inspect for every container (each engine call costs CPU that the run needs): lines of
# "NAME STATUS EXITCODE", STATUS running, exited, ...
states() {
  "$ENGINE" inspect -f '{{.Name}} {{.State.Status}} {{.State.ExitCode}}' "$@" 2>/dev/null | sed 's#^/##'
}
FAILURE="" WORLD_RC=""
while [ -z "$WORLD_RC" ] && [ -z "$FAILURE" ]; do
  sleep 1 & wait $!  # interruptible by INT/TERM
  now="$(states "$PREFIX-world" "${AGENTS[@]}")"
  grep -q "^$PREFIX-world " <<<"$now" || { WORLD_RC=3; FAILURE="the world's container is gone"; }
  while read -r c s code; do
    case "$s" in running|created|configured|initialized|paused) continue ;; esac
    if [ "$c" = "$PREFIX-world" ]; then WORLD_RC=$code
    elif [ "$code" -ne 0 ] && [ -z "$FAILURE" ]; then FAILURE="${c#"$PREFIX"-} died (exit status $code)"
    fi
  done <<<"$now"
done
if [ -z "$FAILURE" ] && { [ "$WORLD_RC" = 0 ] || [ "$WORLD_RC" = 1 ]; }; then
  # After a run every agent ends by itself on the world's end announcement.
  for _ in $(seq 1 10); do
    [ "$(states "${AGENTS[@]}" | awk '$2 == "running"' | wc -l)" -gt 0 ] || break
    sleep 1 & wait $!
  done
  left="$(states "${AGENTS[@]}" | awk '$2 == "running" { print $1 }' | sed "s/^$PREFIX-//" | xargs)"
  [ -z "$left" ] || say "still running 10 s after the end, stopped: $left"
fi
kill "$LOGS_PID" 2>/dev/null || true
wait "$LOGS_PID" 2>/dev/null || true
LOGS_PID=""
if [ "$DISCOVERY" = server ]; then
  # What reached the server: its container's UDP counters (discovery went through it).
  "$ENGINE" exec "$PREFIX-discovery" cat /proc/net/snmp 2>/dev/null |
    awk '$1 == "Udp:" && $2 ~ /^[0-9]/ { print "discovery server: " $2 " UDP datagrams received, " $5 " sent" }' |
    tee "$OUT/discovery.txt"
fi

RC=${WORLD_RC:-3}
case "$RC" in 0|1|2|3) ;; *) FAILURE="${FAILURE:-the world died (exit status $RC)}" ;; esac
[ -z "$FAILURE" ] || { echo "run-local: $FAILURE" >&2; RC=3; }

# --- the summary, as herd run prints it -------------------------------------------------------------
if [ -f "$OUT/summary.json" ] && [ -n "$PYTHON" ]; then
  "$PYTHON" - "$OUT/summary.json" <<'EOF' || true
import json, sys
s = json.load(open(sys.argv[1]))
r = s.get("rtt_us") or {}
print("reached goal %s in %.2f s simulated, %.2f s wall (startup %.2f s); command round trip p50 / p95 / p99 %s / %s / %s us"
      % ("yes" if s.get("reached_goal") else "no", s.get("sim_time_s", 0), s.get("wall_time_s", 0),
         s.get("startup_s", 0), r.get("p50"), r.get("p95"), r.get("p99")))
EOF
  if [ -f "$OUT/trajectory.csv" ] && "$PYTHON" -c 'import matplotlib' 2>/dev/null; then
    "$PYTHON" "$ROOT/scripts/plot_run.py" "$OUT" >/dev/null 2>&1 || true
  fi
fi
say "outputs in $OUT (exit status $RC)"
exit "$RC"
