#!/usr/bin/env bash
# Writes (on stdout) Kubernetes manifests that run SCENARIO with one pod per process, all from the
# one herd image (docker/Dockerfile), UDP only:
#   ConfigMap NAME-scenario        the scenario file, mounted read-only into the world
#   Deployment + Service NAME-discovery   a Fast DDS discovery server (UDP 11811); every process
#                                  gets ROS_DISCOVERY_SERVER=<address>:11811 (--discovery server)
#   Service NAME-world             under the star: the world's hub port (UDP 7399); the world
#                                  listens at its pod IP, every other process gets
#                                  HERD_HUB=<hub address>:7399 (--discovery star)
#   PersistentVolumeClaim NAME-runs       the world's outputs, in NAME-runs:/<NAME>-<scenario>/
#   Job NAME-world                 the world (backoffLimit 0: a failed run is not run again)
#   Deployment NAME-sheepdog, and per sheep a Deployment NAME-sheep-N (or, with --sheep
#                                  statefulset, one StatefulSet NAME-sheep whose ordinal + 1 is the id)
#
# Usage: scripts/gen-k8s.sh SCENARIO [--discovery server|simple] [options] > herd.yaml
#        scripts/gen-k8s.sh --collector [--name NAME] [--image IMAGE] > collect.yaml
#   --discovery M            the words of herd run --discovery: auto (default): star from 64 sheep,
#                            server below (pod networks rarely carry multicast);
#                            server: a discovery server; simple ("multicast"): no server objects, only
#                            for a pod network that carries multicast;
#                            star: the world's participant is the hub, multicast off, and every
#                            container writes the run's static endpoint file (herd-static-endpoints
#                            --sheep N --qos Q, which depends on nothing else) before it starts
#   --hub-address HOST       under the star, the world as the agents dial it (default NAME-world,
#                            the Service's DNS name, resolved by each process at start)
#   --qos NAME               under the star: every process's QoS set (HERD_QOS) and the static
#                            endpoint file's; default reliable_large from 16 sheep, else reliable
#   --discovery-address HOST the server's address as the processes dial it (default NAME-discovery,
#                            the Service's DNS name); podman kube play, which has no Services,
#                            needs the pod's name: NAME-discovery-pod-0
#   --image IMAGE            default herd:latest (on a cluster: REGISTRY/herd:TAG)
#   --pull-policy P          imagePullPolicy (default IfNotPresent)
#   --name NAME              prefix of every object (default herd); labels app.kubernetes.io/instance=NAME
#   --domain N               DDS domain (default 0)
#   --world job|pod          the world as a Job (default) or a bare Pod (restartPolicy Never), which
#                            is what podman kube play runs (it skips Jobs)
#   --sheep deployments|statefulset   one Deployment per sheep (default; podman kube play runs these)
#                            or one StatefulSet of N replicas (ids 1..N, podManagementPolicy Parallel)
#   --startup-timeout S      how long the world waits for every agent and each agent for the world
#                            (default 300: pods may wait for a node or an image pull)
#   --storage SIZE           the claim's size (default 1Gi)
#   --collector              only a Pod NAME-collect that mounts NAME-runs read-only at /herd/run,
#                            to copy the outputs out (kubectl cp NAME-collect:/herd/run/... DIR)
# Exit status: 0, or 2 on bad input (one message naming the argument or the file).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
die() { echo "gen-k8s: $*" >&2; exit 2; }

SCENARIO="" DISCOVERY=auto DS_ADDR="" HUB_ADDR="" QOS="" IMAGE="herd:latest" PULL=IfNotPresent NAME=herd DOMAIN=0
WORLD=job SHEEP=deployments TIMEOUT=300 STORAGE=1Gi COLLECTOR=0
while [ $# -gt 0 ]; do
  case "$1" in
    --discovery) DISCOVERY="${2:?--discovery needs a value}"; shift 2 ;;
    --discovery-address) DS_ADDR="${2:?--discovery-address needs a host}"; shift 2 ;;
    --hub-address) HUB_ADDR="${2:?--hub-address needs a host}"; shift 2 ;;
    --qos) QOS="${2:?--qos needs a value}"; shift 2 ;;
    --image) IMAGE="${2:?--image needs a value}"; shift 2 ;;
    --pull-policy) PULL="${2:?--pull-policy needs a value}"; shift 2 ;;
    --name) NAME="${2:?--name needs a value}"; shift 2 ;;
    --domain) DOMAIN="${2:?--domain needs a value}"; shift 2 ;;
    --world) WORLD="${2:?--world needs a value}"; shift 2 ;;
    --sheep) SHEEP="${2:?--sheep needs a value}"; shift 2 ;;
    --startup-timeout) TIMEOUT="${2:?--startup-timeout needs a value}"; shift 2 ;;
    --storage) STORAGE="${2:?--storage needs a value}"; shift 2 ;;
    --collector) COLLECTOR=1; shift ;;
    -h|--help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *) [ -z "$SCENARIO" ] || die "one scenario only (got '$SCENARIO' and '$1')"; SCENARIO="$1"; shift ;;
  esac
done
# Object names are DNS labels; NAME-sheep-N-pod-0 (podman's pod name) must stay within 63.
[[ "$NAME" =~ ^[a-z]([-a-z0-9]{0,30}[a-z0-9])?$ ]] || die "--name: '$NAME' is not a DNS label of at most 32 characters"
# One vocabulary with herd run --discovery: server or simple (multicast); "multicast" is kept.
case "$DISCOVERY" in simple) DISCOVERY=multicast ;; auto|server|multicast|star) ;; *) die "--discovery: '$DISCOVERY' is not auto, server, simple or star" ;; esac
[ -z "$QOS" ] || [[ "$QOS" =~ ^[a-z_]+$ ]] || die "--qos: '$QOS' is not a QoS set name"
case "$WORLD" in job|pod) ;; *) die "--world: '$WORLD' is not job or pod" ;; esac
case "$SHEEP" in deployments|statefulset) ;; *) die "--sheep: '$SHEEP' is not deployments or statefulset" ;; esac
case "$PULL" in Always|IfNotPresent|Never) ;; *) die "--pull-policy: '$PULL' is not Always, IfNotPresent or Never" ;; esac
[[ "$DOMAIN" =~ ^[0-9]+$ ]] && [ "$DOMAIN" -le 199 ] || die "--domain: '$DOMAIN' is not in [0, 199]"
[[ "$TIMEOUT" =~ ^[0-9]+$ ]] || die "--startup-timeout: '$TIMEOUT' is not a whole number of seconds"
[ -z "$DS_ADDR" ] || [[ "$DS_ADDR" =~ ^[A-Za-z0-9.-]+$ ]] || die "--discovery-address: '$DS_ADDR' is not a host name or an IPv4 address"
[ -n "$DS_ADDR" ] || DS_ADDR="$NAME-discovery"
[ -z "$HUB_ADDR" ] || [[ "$HUB_ADDR" =~ ^[A-Za-z0-9.-]+$ ]] || die "--hub-address: '$HUB_ADDR' is not a host name or an IPv4 address"
[ -n "$HUB_ADDR" ] || HUB_ADDR="$NAME-world"
HUB_PORT=7399  # the star's hub: below every domain's ports (7400 + 250 x domain)

labels() {  # labels COMPONENT INDENT
  printf '%*sapp.kubernetes.io/name: herd\n%*sapp.kubernetes.io/instance: %s\n%*sapp.kubernetes.io/component: %s\n' \
    "$2" "" "$2" "" "$NAME" "$2" "" "$1"
}

if [ "$COLLECTOR" -eq 1 ]; then
  [ -z "$SCENARIO" ] || die "--collector takes no scenario"
  cat <<EOF
# herd: a pod to copy the outputs of '$NAME' out of its claim $NAME-runs:
#   kubectl apply -f <this file>; kubectl wait --for=condition=Ready pod/$NAME-collect
#   kubectl cp $NAME-collect:/herd/run ./runs/k8s; kubectl delete -f <this file>
# Generated by: scripts/gen-k8s.sh --collector --name $NAME --image $IMAGE
apiVersion: v1
kind: Pod
metadata:
  name: $NAME-collect
  labels:
$(labels collect 4)
spec:
  restartPolicy: Never
  containers:
    - name: collect
      image: $IMAGE
      imagePullPolicy: $PULL
      command: [sh, -c, "trap 'exit 0' TERM; sleep 3600 & wait"]
      volumeMounts:
        - {name: runs, mountPath: /herd/run, readOnly: true}
  volumes:
    - name: runs
      persistentVolumeClaim: {claimName: $NAME-runs, readOnly: true}
EOF
  exit 0
fi

[ -n "$SCENARIO" ] || die "usage: gen-k8s.sh SCENARIO [--discovery server|simple] [options] > herd.yaml (see --help)"
INFO="$("$ROOT/scripts/scenario-sheep.sh" "$SCENARIO")" || exit 2
SCEN_NAME="$(sed -n 1p <<<"$INFO")"
read -r -a IDS <<<"$(sed -n 2p <<<"$INFO")"
if [ "$SHEEP" = statefulset ]; then
  for i in "${!IDS[@]}"; do
    [ "${IDS[$i]}" -eq $((i + 1)) ] || die "$SCENARIO: formation.sheep: --sheep statefulset needs the ids 1..N (the ordinal + 1 is the id)"
  done
fi
RUN_DIR="/herd/run/$NAME-$SCEN_NAME"
# auto: the star from 64 sheep as herd run picks it (herd/commands.hpp kStarSheep), a server below.
if [ "$DISCOVERY" = auto ]; then
  if [ ${#IDS[@]} -ge 64 ]; then DISCOVERY=star; else DISCOVERY=server; fi
fi
MAX_ID="${IDS[-1]}"  # ascending: the static endpoint file covers ids 1..MAX_ID
if [ "$DISCOVERY" = star ]; then
  [ -n "$QOS" ] || { [ ${#IDS[@]} -ge 16 ] && QOS=reliable_large || QOS=reliable; }
fi
# hub_port: under the star, the world container's hub port (what Service NAME-world forwards to).
hub_port() {
  [ "$DISCOVERY" = star ] || return 0
  echo "          ports:"
  echo "            - {name: hub, containerPort: $HUB_PORT, protocol: UDP}"
}
# static_first: under the star, the shell command that writes the static endpoint file first.
static_first() {
  [ "$DISCOVERY" != star ] ||
    printf '%s' "herd-static-endpoints --sheep $MAX_ID --qos \"\$HERD_QOS\" --out \"\$HERD_STATIC_ENDPOINTS\" >/dev/null && "
}
# starts PROGRAM: the head of a command list; under the star the container first writes the static
# endpoint file, then execs the program with the rest of the list.
starts() {
  if [ "$DISCOVERY" = star ]; then
    echo "[sh, -c, '$(static_first)exec \"\$0\" \"\$@\"', $1"
  else
    echo "[$1"
  fi
}

# The environment every herd process gets, at INDENT 10 (a container's env list).
env_block() {
  cat <<EOF
          env:
            - {name: HERD_DOMAIN, value: "$DOMAIN"}
            - {name: HERD_TRANSPORT, value: udp}
EOF
  [ "$DISCOVERY" != server ] ||
    echo "            - {name: ROS_DISCOVERY_SERVER, value: \"$DS_ADDR:11811\"}"
  [ "$DISCOVERY" != star ] || cat <<EOF
            - {name: HERD_QOS, value: $QOS}
            - {name: HERD_DISCOVERY, value: static}
            - {name: HERD_STATIC_ENDPOINTS, value: /tmp/herd-static-endpoints.xml}
EOF
  [ "$DISCOVERY" != star ] || [ "${1:-}" = world ] ||
    echo "            - {name: HERD_HUB, value: \"$HUB_ADDR:$HUB_PORT\"}"
  # The world listens at its own pod IP (a Service's address is on no interface of the pod).
  [ "$DISCOVERY" != star ] || [ "${1:-}" != world ] || cat <<EOF
            - name: POD_IP
              valueFrom: {fieldRef: {fieldPath: status.podIP}}
            - {name: HERD_HUB, value: "\$(POD_IP):$HUB_PORT"}
EOF
}
# deployment NAME COMPONENT ARGS-FLOW-LIST: one replica of the herd image running ARGS.
deployment() {
  cat <<EOF
---
apiVersion: apps/v1
kind: Deployment
metadata:
  name: $1
  labels:
$(labels "$2" 4)
spec:
  replicas: 1
  selector:
    matchLabels: {app.kubernetes.io/instance: $NAME, app.kubernetes.io/component: $2, herd/process: $1}
  template:
    metadata:
      labels:
$(labels "$2" 8)
        herd/process: $1
    spec:
      containers:
        - name: $2
          image: $IMAGE
          imagePullPolicy: $PULL
          command: $3
EOF
  [ "$2" = discovery ] || env_block
}

cat <<EOF
# herd: scenario '$SCEN_NAME' (${#IDS[@]} sheep) with one pod per process, UDP only, DDS domain $DOMAIN,
# discovery: $(case "$DISCOVERY" in server) echo "server at $DS_ADDR:11811" ;; star) echo "star around the world at $HUB_ADDR:$HUB_PORT, static endpoints, QoS set $QOS" ;; *) echo multicast ;; esac).
# Generated by: scripts/gen-k8s.sh $SCENARIO --discovery $DISCOVERY$( [ "$DISCOVERY" != star ] || echo " --qos $QOS") --name $NAME --image $IMAGE --world $WORLD --sheep $SHEEP
#   kubectl apply -f <this file>
#   kubectl logs -f job/$NAME-world      (the world's output, until it ends; then its exit status:)
#   kubectl get pod -l app.kubernetes.io/instance=$NAME,app.kubernetes.io/component=world \\
#     -o jsonpath='{.items[0].status.containerStatuses[0].state.terminated.exitCode}'
#   (a Job is complete only on exit 0; 1, goal not reached, marks it failed)
#   the outputs: $NAME-runs:$RUN_DIR (scripts/gen-k8s.sh --collector --name $NAME)
#   kubectl delete -f <this file>     (also deletes the claim: copy the outputs out first)
# podman kube play runs it with --world pod and --discovery-address $NAME-discovery-pod-0.
apiVersion: v1
kind: ConfigMap
metadata:
  name: $NAME-scenario
  labels:
$(labels scenario 4)
data:
  scenario.yaml: |
$(sed 's/^/    /' "$SCENARIO")
---
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: $NAME-runs
  labels:
$(labels runs 4)
spec:
  accessModes: [ReadWriteOnce]
  resources:
    requests: {storage: $STORAGE}
EOF

if [ "$DISCOVERY" = server ]; then
  deployment "$NAME-discovery" discovery '[fast-discovery-server, -i, "0", -l, "0.0.0.0", -p, "11811"]'
  cat <<EOF
          ports:
            - {name: discovery, containerPort: 11811, protocol: UDP}
---
apiVersion: v1
kind: Service
metadata:
  name: $NAME-discovery
  labels:
$(labels discovery 4)
spec:
  selector: {app.kubernetes.io/instance: $NAME, app.kubernetes.io/component: discovery}
  ports:
    - {name: discovery, port: 11811, targetPort: 11811, protocol: UDP}
EOF
fi

if [ "$DISCOVERY" = star ]; then
  cat <<EOF
---
apiVersion: v1
kind: Service
metadata:
  name: $NAME-world
  labels:
$(labels world 4)
spec:
  selector: {app.kubernetes.io/instance: $NAME, app.kubernetes.io/component: world}
  ports:
    - {name: hub, port: $HUB_PORT, targetPort: $HUB_PORT, protocol: UDP}
EOF
fi

# The world: a Job (a run to completion) or a bare Pod.
WORLD_POD_SPEC="$(cat <<EOF
      restartPolicy: Never
      containers:
        - name: world
          image: $IMAGE
          imagePullPolicy: $PULL
          command: $(starts herd-world), --scenario, /herd/scenario/scenario.yaml, --out, $RUN_DIR, --udp,
                    --startup-timeout, "$TIMEOUT"]
$(env_block world)
$(hub_port)
          volumeMounts:
            - {name: scenario, mountPath: /herd/scenario, readOnly: true}
            - {name: runs, mountPath: /herd/run}
      volumes:
        - name: scenario
          configMap: {name: $NAME-scenario}
        - name: runs
          persistentVolumeClaim: {claimName: $NAME-runs}
EOF
)"
if [ "$WORLD" = job ]; then
  cat <<EOF
---
apiVersion: batch/v1
kind: Job
metadata:
  name: $NAME-world
  labels:
$(labels world 4)
spec:
  backoffLimit: 0
  template:
    metadata:
      labels:
$(labels world 8)
    spec:
$WORLD_POD_SPEC
EOF
else
  cat <<EOF
---
apiVersion: v1
kind: Pod
metadata:
  name: $NAME-world
  labels:
$(labels world 4)
spec:
$(sed 's/^  //' <<<"$WORLD_POD_SPEC")
EOF
fi

deployment "$NAME-sheepdog" sheepdog "$(starts herd-sheepdog), --udp, --wait, \"$TIMEOUT\"]"

if [ "$SHEEP" = deployments ]; then
  for id in "${IDS[@]}"; do
    deployment "$NAME-sheep-$id" sheep "$(starts herd-sheep), --id, \"$id\", --udp, --wait, \"$TIMEOUT\"]"
  done
else
  cat <<EOF
---
apiVersion: v1
kind: Service
metadata:
  name: $NAME-sheep
  labels:
$(labels sheep 4)
spec:
  clusterIP: None
  selector: {app.kubernetes.io/instance: $NAME, app.kubernetes.io/component: sheep}
---
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: $NAME-sheep
  labels:
$(labels sheep 4)
spec:
  serviceName: $NAME-sheep
  replicas: ${#IDS[@]}
  podManagementPolicy: Parallel
  selector:
    matchLabels: {app.kubernetes.io/instance: $NAME, app.kubernetes.io/component: sheep}
  template:
    metadata:
      labels:
$(labels sheep 8)
    spec:
      containers:
        - name: sheep
          image: $IMAGE
          imagePullPolicy: $PULL
          # The pod is NAME-sheep-<ordinal>; sheep ids are 1..N. (\$\$ is a literal \$ for the kubelet.)
          command: [sh, -c, '$(static_first)exec herd-sheep --id "\$\$((\${HOSTNAME##*-} + 1))" --udp --wait $TIMEOUT']
$(env_block)
EOF
fi
