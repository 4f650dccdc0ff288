#!/usr/bin/env bash
# ctest: the manifests of scripts/gen-k8s.sh, read back with python3-yaml (no cluster, no
# container): for large_formation (9 sheep) and open_field, with one Deployment per sheep and with a
# StatefulSet, with the discovery server and with multicast. Every process is there once with its
# id, from the one image, UDP only, on the same domain; the processes dial the discovery Service,
# which selects the server's pod; the world (a Job, or a Pod with --world pod) mounts the scenario
# ConfigMap where --scenario points and the claim where --out points; the ConfigMap holds the
# scenario file itself. Under the star (--discovery star, and auto at 64 sheep): a Service
# NAME-world selects the world's pod on UDP 7399, the world's hub is its pod IP (downward API), every
# other process's hub is NAME-world:7399, nobody has a discovery server, and every container's
# command first writes the static endpoint file, the same bytes herd-static-endpoints writes for
# the scenario (run here with the build's herd-static-endpoints when it is built). Bad arguments
# exit 2. Exit 77 when python3-yaml is missing.
# Usage: k8s_manifests_test.sh SOURCE_DIR BUILD_DIR
set -uo pipefail
SRC="${1:?usage: k8s_manifests_test.sh SOURCE_DIR BUILD_DIR}"
BUILD="${2:?}"
TEST_NAME="k8s manifests"
source "$(dirname "$0")/lib.sh"
"$PYTHON" -c 'import yaml' 2>/dev/null || skip "python3-yaml is not installed (apt-get install python3-yaml)"
GEN="$SRC/scripts/gen-k8s.sh"
WORK="$BUILD/test-runs/containers/k8s-manifests"
rm -rf "$WORK"
mkdir -p "$WORK"

# check FILE SCENARIO SHEEP DISCOVERY(server|multicast|star) WORLD(job|pod) SHEEPKIND(deployments|statefulset)
check() {
  "$PYTHON" - "$@" "$BUILD/bin/herd-static-endpoints" "$WORK" <<'PY' || fail "$(basename "$1"): see above"
import sys, yaml, os, shlex, subprocess, filecmp
path, scen, n, ds, world_kind, sheep_kind = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4], sys.argv[5], sys.argv[6]
tool, work = sys.argv[7], sys.argv[8]
docs = [d for d in yaml.safe_load_all(open(path)) if d]
errors = []
by = {}
for d in docs:
    by.setdefault(d["kind"], []).append(d)
def one(kind, name):
    m = [d for d in by.get(kind, []) if d["metadata"]["name"] == name]
    if len(m) != 1:
        errors.append("%d %s named %s, expected 1" % (len(m), kind, name))
        return None
    return m[0]
def pod_spec(d):
    return d["spec"] if d["kind"] == "Pod" else d["spec"]["template"]["spec"]
def container(d):
    cs = pod_spec(d)["containers"]
    if len(cs) != 1:
        errors.append("%s: %d containers" % (d["metadata"]["name"], len(cs)))
    return cs[0]
def env(c):
    return {e["name"]: e.get("value", e.get("valueFrom")) for e in c.get("env") or []}
def unwrap(cmd):
    # Under the star: [sh, -c, 'herd-static-endpoints ... && exec "$0" "$@"', PROGRAM, ARGS...].
    return cmd[3:] if cmd[:2] == ["sh", "-c"] and len(cmd) > 3 else cmd
static_checked = []
def check_static(proc, script, c):
    # The container's own shell line, with the build's tool: the file must be the scenario's.
    if "herd-static-endpoints --sheep" not in script:
        errors.append(proc + ": the command does not write the static endpoint file first: " + script); return
    if not os.access(tool, os.X_OK) or static_checked: return
    mine, ref = os.path.join(work, "static-" + proc + ".xml"), os.path.join(work, "static-ref.xml")
    e = dict(os.environ, HERD_QOS=env(c)["HERD_QOS"], HERD_STATIC_ENDPOINTS=mine,
             PATH=os.path.dirname(tool) + ":" + os.environ["PATH"], HOSTNAME="herd-sheep-0")
    line = script.replace("$$", "$").split("exec ")[0] + "true"
    subprocess.run(["sh", "-c", line], env=e, check=False)
    subprocess.run([tool, "--scenario", scen, "--qos", env(c)["HERD_QOS"], "--out", ref], check=True, stdout=subprocess.DEVNULL)
    if not os.path.exists(mine) or not filecmp.cmp(mine, ref, shallow=False):
        errors.append(proc + ": the static endpoint file its command writes is not the scenario's")
    static_checked.append(proc)
name = "herd"
images = set()
procs = {}
cm = one("ConfigMap", name + "-scenario")
if cm and cm["data"]["scenario.yaml"].rstrip("\n") != open(scen).read().rstrip("\n"):
    errors.append("the ConfigMap does not hold the scenario file as it is")
pvc = one("PersistentVolumeClaim", name + "-runs")
world = one("Job" if world_kind == "job" else "Pod", name + "-world")
if world is not None:
    if world_kind == "job" and world["spec"].get("backoffLimit") != 0:
        errors.append("the world's Job may retry (backoffLimit is not 0)")
    if pod_spec(world).get("restartPolicy") != "Never":
        errors.append("the world's pod restarts")
    c = container(world)
    cmd = unwrap([str(x) for x in c["command"]])
    procs["world"] = (c, [str(x) for x in c["command"]])
    mounts = {m["name"]: m for m in c.get("volumeMounts") or []}
    vols = {v["name"]: v for v in pod_spec(world).get("volumes") or []}
    scen_path, out_path = cmd[cmd.index("--scenario") + 1], cmd[cmd.index("--out") + 1]
    ok_scen = any(v.get("configMap", {}).get("name") == name + "-scenario" and mounts.get(k, {}).get("readOnly")
                  and scen_path == mounts[k]["mountPath"] + "/scenario.yaml" for k, v in vols.items())
    ok_out = any(v.get("persistentVolumeClaim", {}).get("claimName") == name + "-runs" and k in mounts
                 and not mounts[k].get("readOnly") and out_path.startswith(mounts[k]["mountPath"] + "/")
                 for k, v in vols.items())
    if not ok_scen: errors.append("the world's --scenario %s is not the ConfigMap mounted read-only" % scen_path)
    if not ok_out: errors.append("the world's --out %s is not on the claim" % out_path)
dog = one("Deployment", name + "-sheepdog")
if dog: procs["sheepdog"] = (container(dog), [str(x) for x in container(dog)["command"]])
if sheep_kind == "deployments":
    for i in range(1, n + 1):
        d = one("Deployment", "%s-sheep-%d" % (name, i))
        if d:
            c = container(d); cmd = unwrap([str(x) for x in c["command"]])
            procs["sheep-%d" % i] = (c, [str(x) for x in c["command"]])
            if cmd[:1] != ["herd-sheep"] or cmd[cmd.index("--id") + 1] != str(i):
                errors.append("sheep-%d: command %s" % (i, cmd))
    if by.get("StatefulSet"): errors.append("a StatefulSet besides the Deployments")
else:
    s = one("StatefulSet", name + "-sheep")
    if s:
        if s["spec"]["replicas"] != n: errors.append("StatefulSet replicas %s, expected %d" % (s["spec"]["replicas"], n))
        if s["spec"].get("podManagementPolicy") != "Parallel": errors.append("StatefulSet pods start one by one")
        svc = one("Service", s["spec"]["serviceName"])
        c = container(s); procs["sheep"] = (c, [str(x) for x in c["command"]])
        # The id from the ordinal, as the pod's shell computes it (the kubelet turns $$ into $).
        script = procs["sheep"][1][-1].replace("$$", "$").split("&& ")[-1]  # the star's file first
        for ordinal in (0, n - 1):
            out = os.popen("HOSTNAME=%s-sheep-%d sh -c %s" % (name, ordinal, "'" + script.replace("exec herd-sheep", "echo") + "'")).read().split()
            if out[:2] != ["--id", str(ordinal + 1)]:
                errors.append("StatefulSet pod %d gets %s, expected --id %d" % (ordinal, out[:2], ordinal + 1))
    sheep_deps = [d for d in by.get("Deployment", []) if "-sheep-" in d["metadata"]["name"]]
    if sheep_deps: errors.append("sheep Deployments besides the StatefulSet")
disc = [d for d in by.get("Deployment", []) if d["metadata"]["name"] == name + "-discovery"]
if ds == "server":
    dd = one("Deployment", name + "-discovery")
    svc = one("Service", name + "-discovery")
    if dd and svc:
        c = container(dd)
        images.add(c["image"])
        if c["command"][0] != "fast-discovery-server": errors.append("discovery: command %s" % c["command"])
        labels = dd["spec"]["template"]["metadata"]["labels"]
        if any(labels.get(k) != v for k, v in svc["spec"]["selector"].items()):
            errors.append("the discovery Service does not select the server's pod")
        port = svc["spec"]["ports"][0]
        if port["port"] != 11811 or port.get("protocol") != "UDP": errors.append("the Service is not UDP 11811")
elif disc or any(d["metadata"]["name"] == name + "-discovery" for d in by.get("Service", [])):
    errors.append("discovery server objects with --discovery " + ds)
hub_svc = [d for d in by.get("Service", []) if d["metadata"]["name"] == name + "-world"]
if ds == "star":
    svc = one("Service", name + "-world")
    if svc and world is not None:
        labels = (world["metadata"] if world_kind == "pod" else world["spec"]["template"]["metadata"])["labels"]
        if any(labels.get(k) != v for k, v in svc["spec"]["selector"].items()):
            errors.append("the world's Service does not select the world's pod")
        port = svc["spec"]["ports"][0]
        if port["port"] != 7399 or port["targetPort"] != 7399 or port.get("protocol") != "UDP":
            errors.append("the world's Service is not UDP 7399")
elif hub_svc:
    errors.append("a hub Service without the star")
for p, (c, cmd) in procs.items():
    images.add(c["image"])
    e = env(c)
    if "--udp" not in " ".join(cmd) or e.get("HERD_TRANSPORT") != "udp": errors.append(p + ": not UDP only")
    if e.get("HERD_DOMAIN") != "7": errors.append(p + ": HERD_DOMAIN %s, expected 7" % e.get("HERD_DOMAIN"))
    if ds == "server" and e.get("ROS_DISCOVERY_SERVER") != name + "-discovery:11811":
        errors.append(p + ": ROS_DISCOVERY_SERVER %s, expected the Service %s-discovery:11811" % (e.get("ROS_DISCOVERY_SERVER"), name))
    if ds != "server" and "ROS_DISCOVERY_SERVER" in e: errors.append(p + ": ROS_DISCOVERY_SERVER with " + ds)
    if ds != "star":
        if "HERD_HUB" in e or cmd[:1] == ["sh"] and "static" in cmd[-1]: errors.append(p + ": a hub or static endpoints without the star")
        continue
    want_hub = "$(POD_IP):7399" if p == "world" else name + "-world:7399"
    if e.get("HERD_HUB") != want_hub: errors.append(p + ": HERD_HUB %s, expected %s" % (e.get("HERD_HUB"), want_hub))
    if p == "world":
        names = [x["name"] for x in c["env"]]
        pod_ip = e.get("POD_IP") or {}
        if pod_ip.get("fieldRef", {}).get("fieldPath") != "status.podIP" or names.index("POD_IP") > names.index("HERD_HUB"):
            errors.append("world: POD_IP is not its pod IP defined before HERD_HUB")
    if e.get("HERD_DISCOVERY") != "static" or not e.get("HERD_STATIC_ENDPOINTS"):
        errors.append(p + ": not HERD_DISCOVERY=static with HERD_STATIC_ENDPOINTS")
    check_static(p, cmd[2] if cmd[:2] == ["sh", "-c"] else "", c)
if images != {"registry.example/herd:1"}: errors.append("images %s, expected only registry.example/herd:1" % sorted(images))
if errors:
    print("\n".join("  " + os.path.basename(path) + ": " + e for e in errors)); sys.exit(1)
print("ok   %s: %d sheep (%s), world as a %s, discovery %s, %d objects" % (os.path.basename(path), n, sheep_kind, world_kind, ds, len(docs)))
PY
}

gen() {  # gen OUT SCENARIO ARGS...
  local out=$1; shift
  "$GEN" "$@" --image registry.example/herd:1 --domain 7 >"$WORK/$out" 2>"$WORK/$out.err" ||
    { fail "gen-k8s.sh $*: exit $? ($(head -n 1 "$WORK/$out.err"))"; return 1; }
}
LARGE="$SRC/scenarios/large_formation.yaml" OPEN="$SRC/scenarios/open_field.yaml"
gen large.yaml "$LARGE" && check "$WORK/large.yaml" "$LARGE" 9 server job deployments
gen large-sts.yaml "$LARGE" --sheep statefulset && check "$WORK/large-sts.yaml" "$LARGE" 9 server job statefulset
gen open-mc.yaml "$OPEN" --discovery multicast --world pod && check "$WORK/open-mc.yaml" "$OPEN" 4 multicast pod deployments
gen open-star.yaml "$OPEN" --discovery star && check "$WORK/open-star.yaml" "$OPEN" 4 star job deployments
gen large-star-sts.yaml "$LARGE" --discovery star --world pod --sheep statefulset &&
  check "$WORK/large-star-sts.yaml" "$LARGE" 9 star pod statefulset
# auto: the star from 64 sheep (a generated formation, when the build has herd).
if [ -x "$BUILD/bin/herd" ] && "$BUILD/bin/herd" generate --sheep 64 --out "$WORK/sheep64.yaml" >/dev/null; then
  gen auto64.yaml "$WORK/sheep64.yaml" && check "$WORK/auto64.yaml" "$WORK/sheep64.yaml" 64 star job deployments
  gen auto9.yaml "$LARGE" && grep -q "^# discovery: server" "$WORK/auto9.yaml" ||
    fail "auto below 64 sheep is not the discovery server"
else
  echo "not checked: auto at 64 sheep ($BUILD/bin/herd is not built)"
fi

# Bad input: exit 2 and a message naming what is wrong.
bad() {  # bad WORD ARGS...: gen-k8s.sh ARGS exits 2 with WORD in its message
  local word=$1; shift
  "$GEN" "$@" >/dev/null 2>"$WORK/bad.err"
  local rc=$?
  if [ "$rc" -eq 2 ] && grep -q -- "$word" "$WORK/bad.err"; then echo "ok   exit 2: $(head -n 1 "$WORK/bad.err")"
  else fail "gen-k8s.sh $*: exit $rc, expected 2 with '$word' ($(head -n 1 "$WORK/bad.err"))"; fi
}
sed 's/{id: 3,/{id: 5,/; s/\[2, 3\], \[3, 1\], \[4, 1\], \[4, 3\]/[2, 5], [5, 1], [4, 1], [4, 5]/' "$OPEN" >"$WORK/gap.yaml"
bad "ids 1..N" "$WORK/gap.yaml" --sheep statefulset
bad "no such file" "$WORK/none.yaml"
bad "--name" "$OPEN" --name Bad_Name
bad "--discovery" "$OPEN" --discovery broadcast
bad "--hub-address" "$OPEN" --discovery star --hub-address "bad host"
bad "--domain" "$OPEN" --domain 500
finish "$TEST_NAME"
