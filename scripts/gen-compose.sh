#!/usr/bin/env bash
# Writes (on stdout) a compose file that runs SCENARIO as separate containers on one network:
# the world, the sheepdog and one service per sheep, all from the one herd image (docker/Dockerfile),
# UDP only. Discovery (--discovery, the words of herd run --discovery):
#   auto (default)  star from 64 sheep (not with --secure), simple below;
#   simple          multicast announcements on the compose network;
#   server          a discovery-server service too, and every herd service is given
#                   ROS_DISCOVERY_SERVER=discovery:11811 (Fast DDS makes it a discovery-server client);
#                   --discovery-server is the same;
#   star            the world's participant is the hub: every service gets HERD_HUB=world:7399 (the
#                   service name, resolved by each process at start; the agents start after the
#                   world), multicast off; and each container writes the run's static endpoint file
#                   with herd-static-endpoints --sheep N --qos Q before it starts (the file depends
#                   on nothing else, so every container makes the same one). With --secure the
#                   endpoints are discovered instead (static endpoints do not work with DDS Security).
# With --secure, DDS Security: each service mounts only its own identity folder of a keystore made
# by `herd keys SCENARIO --out DIR` (read-only, at /herd/keys/<service>) and runs with --keys.
#
# Usage: scripts/gen-compose.sh SCENARIO [--discovery auto|simple|server|star] [--qos NAME]
#          [--secure] [--base DIR] > FILE
#   --qos NAME   QoS set of every process (HERD_QOS) and of the static endpoint file, under the star
#                only; default reliable_large from 16 sheep, else reliable.
#   --base DIR   the directory FILE will live in (default: docker/); the scenario, the build
#                context and the run directory are written relative to it.
#
# In the file: ${HERD_DOMAIN:-0} (DDS domain), ${HERD_IMAGE:-herd:latest},
# ${HERD_RUN_DIR:-<repo>/runs/compose-<scenario>} (the world's outputs) and, with --secure,
# ${HERD_KEYS_DIR:-<repo>/runs/keys-<scenario>} (the keystore) come from the environment.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PYTHON=/usr/bin/python3
[ -x "$PYTHON" ] || PYTHON="$(command -v python3)"
die() { echo "gen-compose: $*" >&2; exit 2; }

SCENARIO="" DISCOVERY=0 MODE=auto QOS="" SECURE=0 BASE="$ROOT/docker"
HUB_PORT=7399  # the star's hub: below every domain's ports (7400 + 250 x domain)
while [ $# -gt 0 ]; do
  case "$1" in
    --discovery-server) MODE=server; shift ;;
    --discovery) MODE="${2:?--discovery needs a value}"; shift 2 ;;
    --qos) QOS="${2:?--qos needs a value}"; shift 2 ;;
    --secure) SECURE=1; shift ;;
    --base) BASE="${2:?--base needs a directory}"; shift 2 ;;
    -h|--help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *) [ -z "$SCENARIO" ] || die "one scenario only"; SCENARIO="$1"; shift ;;
  esac
done
[ -n "$SCENARIO" ] || die "usage: gen-compose.sh SCENARIO [--discovery auto|simple|server|star] [--qos NAME] [--secure] [--base DIR] > FILE"
case "$MODE" in multicast) MODE=simple ;; auto|simple|server|star) ;; *) die "--discovery: '$MODE' is not auto, simple, server or star" ;; esac
[ -z "$QOS" ] || [[ "$QOS" =~ ^[a-z_]+$ ]] || die "--qos: '$QOS' is not a QoS set name"
[ -f "$SCENARIO" ] || die "$SCENARIO: no such file"

INFO="$("$ROOT/scripts/scenario-sheep.sh" "$SCENARIO")" || exit 2
NAME="$(sed -n 1p <<<"$INFO")"
read -r -a IDS <<<"$(sed -n 2p <<<"$INFO")"
MAX_ID="${IDS[-1]}"  # ascending: the static endpoint file covers ids 1..MAX_ID
# auto: the star from 64 sheep as herd run picks it (herd/commands.hpp kStarSheep), simple below.
if [ "$MODE" = auto ]; then
  if [ "$SECURE" -eq 0 ] && [ ${#IDS[@]} -ge 64 ]; then MODE=star; else MODE=simple; fi
fi
[ "$MODE" != server ] || DISCOVERY=1
STAR=0 STATIC=0
if [ "$MODE" = star ]; then
  STAR=1
  [ "$SECURE" -eq 1 ] || STATIC=1
  [ -n "$QOS" ] || { [ ${#IDS[@]} -ge 16 ] && QOS=reliable_large || QOS=reliable; }
fi

mkdir -p "$BASE" 2>/dev/null || true
# A path relative to BASE, always starting with . or .. (compose reads a bare name as a named volume).
rel() {
  "$PYTHON" -c 'import os, sys
r = os.path.relpath(os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2]))
print(r if r == "." or r.startswith("..") else "./" + r)' "$1" "$BASE"
}
CONTEXT="$(rel "$ROOT")"
SCEN_REL="$(rel "$SCENARIO")"
RUNS_REL="$(rel "$ROOT/runs")/compose-$NAME"
KEYS_REL="$(rel "$ROOT/runs")/keys-$NAME"
# keys_volume NAME: with --secure, the service's own identity folder (nothing else of the keystore).
keys_volume() {
  [ "$SECURE" -eq 1 ] || return 0
  echo "      - \${HERD_KEYS_DIR:-$KEYS_REL}/$1:/herd/keys/$1:ro"
}
keys_flag() { [ "$SECURE" -eq 0 ] || echo ", --keys, /herd/keys"; }
# starts PROGRAM: the head of a command list; under the star with static endpoints the container
# first writes the static endpoint file, then execs the program with the rest of the list
# ($$ is a literal $ for compose).
starts() {
  if [ "$STATIC" -eq 1 ]; then
    echo "[sh, -c, 'herd-static-endpoints --sheep $MAX_ID --qos \"\$\$HERD_QOS\" --out \"\$\$HERD_STATIC_ENDPOINTS\" >/dev/null && exec \"\$\$0\" \"\$\$@\"',
              $1"
  else
    echo "[$1"
  fi
}
# after_world: under the star an agent resolves the world's name when it starts.
after_world() { [ "$STAR" -eq 0 ] || echo "    depends_on: [world]"; }
DOCKERFILE="docker/Dockerfile"

cat <<EOF
# herd: scenario '$NAME' (${#IDS[@]} sheep) as separate containers, one service per process, UDP only.
# Generated by: scripts/gen-compose.sh $SCENARIO$( [ "$DISCOVERY" -eq 0 ] || echo " --discovery-server")$( [ "$STAR" -eq 0 ] || echo " --discovery star --qos $QOS")$( [ "$SECURE" -eq 0 ] || echo " --secure")
# Paths are relative to this file's directory. From the repository root:
#   docker compose -f <this file> build
#   HERD_DOMAIN=0 docker compose -f <this file> up --abort-on-container-exit --exit-code-from world
# The world writes summary.json etc. to \${HERD_RUN_DIR} (default $RUNS_REL).
EOF
if [ "$SECURE" -eq 1 ]; then
  cat <<EOF
# DDS Security: first make the keystore (its private/ CA keys stay on that machine):
#   herd keys $SCENARIO --out \${HERD_KEYS_DIR:-$KEYS_REL}
# Each service mounts only its own identity folder.
EOF
fi
cat <<EOF
version: "3.9"

x-herd: &herd
  image: \${HERD_IMAGE:-herd:latest}
  build:
    context: $CONTEXT
    dockerfile: $DOCKERFILE
  init: true
  networks: [herd]
EOF
if [ "$DISCOVERY" -eq 1 ]; then
  cat <<'EOF'
  depends_on: [discovery]
  environment:
    HERD_DOMAIN: ${HERD_DOMAIN:-0}
    HERD_TRANSPORT: udp
    # Fast DDS 2.9 makes every participant a client of this server (a name or an IP).
    ROS_DISCOVERY_SERVER: discovery:11811
EOF
else
  cat <<'EOF'
  environment:
    HERD_DOMAIN: ${HERD_DOMAIN:-0}
    HERD_TRANSPORT: udp
EOF
fi
if [ "$STAR" -eq 1 ]; then
  cat <<EOF
    HERD_QOS: $QOS
    # The star: the world's participant listens at world:$HUB_PORT, every other one announces
    # itself there only (no multicast); each process resolves the name when it starts.
    HERD_HUB: world:$HUB_PORT
EOF
  [ "$STATIC" -eq 0 ] || cat <<'EOF'
    # Endpoints matched from the static endpoint file each container writes when it starts.
    HERD_DISCOVERY: static
    HERD_STATIC_ENDPOINTS: /tmp/herd-static-endpoints.xml
EOF
fi
cat <<EOF

services:
EOF
if [ "$DISCOVERY" -eq 1 ]; then
  cat <<'EOF'
  discovery:
    image: ${HERD_IMAGE:-herd:latest}
    init: true
    networks: [herd]
    command: [fast-discovery-server, -i, "0", -l, "0.0.0.0", -p, "11811"]

EOF
fi
cat <<EOF
  world:
    <<: *herd
    command: $(starts herd-world), --scenario, /herd/scenario.yaml, --out, /herd/run, --udp,
              --startup-timeout, "120"$(keys_flag)]
    volumes:
      - $SCEN_REL:/herd/scenario.yaml:ro
      - \${HERD_RUN_DIR:-$RUNS_REL}:/herd/run
EOF
keys_volume world
cat <<EOF

  sheepdog:
    <<: *herd
    command: $(starts herd-sheepdog), --udp, --wait, "120"$(keys_flag)]
EOF
after_world
[ "$SECURE" -eq 0 ] || { echo "    volumes:"; keys_volume sheepdog; }
for id in "${IDS[@]}"; do
  cat <<EOF

  sheep-$id:
    <<: *herd
    command: $(starts herd-sheep), --id, "$id", --udp, --wait, "120"$(keys_flag)]
EOF
  after_world
  [ "$SECURE" -eq 0 ] || { echo "    volumes:"; keys_volume "sheep-$id"; }
done
cat <<'EOF'

networks:
  herd:
    driver: bridge
EOF
