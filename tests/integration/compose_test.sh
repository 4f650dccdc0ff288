#!/usr/bin/env bash
# ctest: the compose files of scripts/gen-compose.sh. For scenarios/large_formation.yaml (9 sheep)
# and an 8-sheep cut of it, with and without --discovery-server: services == sheep + 2 (+1 for the
# discovery server), one herd-sheep service per sheep id, every herd service UDP only with
# HERD_DOMAIN from the environment, the scenario mounted read-only into the world; and the file
# passes `docker-compose config` when docker-compose is installed, else a structural check with
# python3-yaml (the output says which ran). Also: docker/compose.yaml,
# docker/compose.discovery.yaml and docker/compose.secure.yaml are what gen-compose.sh makes for
# open_field today, and a --secure file mounts into each service only its own identity folder.
# Under the star (--discovery star, and auto at 64 sheep): every service's hub is world:7399, every
# agent starts after the world, no discovery server, and every container's command first writes
# the static endpoint file: the same bytes herd-static-endpoints writes for the scenario (run here
# with the build's herd-static-endpoints when it is built).
# No container is started. Exit 77 when neither docker-compose nor python3-yaml is there.
# Usage: compose_test.sh SOURCE_DIR BUILD_DIR
set -uo pipefail

SRC="${1:?usage: compose_test.sh SOURCE_DIR BUILD_DIR}"
BUILD="${2:?usage: compose_test.sh SOURCE_DIR BUILD_DIR}"
GEN="$SRC/scripts/gen-compose.sh"
PYTHON=/usr/bin/python3
[ -x "$PYTHON" ] || PYTHON="$(command -v python3)"
WORK="$BUILD/test-runs/compose"
rm -rf "$WORK"
mkdir -p "$WORK"

HAVE_YAML=0 HAVE_COMPOSE=0
"$PYTHON" -c 'import yaml' 2>/dev/null && HAVE_YAML=1
command -v docker-compose >/dev/null 2>&1 && docker-compose version >/dev/null 2>&1 && HAVE_COMPOSE=1
if [ "$HAVE_COMPOSE" -eq 1 ]; then
  echo "validation: $(docker-compose version --short 2>/dev/null | sed 's/^/docker-compose /') config" \
    "(no engine needed)$( [ "$HAVE_YAML" -eq 1 ] && echo ", then a structural check of its output with python3-yaml")"
elif [ "$HAVE_YAML" -eq 1 ]; then
  echo "validation: python3-yaml structural check only (docker-compose is not installed:" \
    "apt-get install docker-compose)"
else
  echo "SKIP: neither docker-compose nor python3-yaml is installed: nothing can validate a compose file"
  exit 77
fi

FAILED=0
fail() { echo "FAIL: $*"; FAILED=1; }

# An 8-sheep formation: large_formation without follower 9 (and its two edges) stays minimally
# persistent (2N - 3 = 13 edges).
sed -e '/{id: 9,/d' -e 's/, \[9, 7\], \[9, 8\]//' -e 's/^name: large_formation/name: formation_8/' \
  "$SRC/scenarios/large_formation.yaml" >"$WORK/formation_8.yaml"
if [ -x "$BUILD/bin/herd" ]; then
  "$BUILD/bin/herd" check "$WORK/formation_8.yaml" >/dev/null 2>&1 ||
    fail "the 8-sheep scenario is not valid: $("$BUILD/bin/herd" check "$WORK/formation_8.yaml" 2>&1 | head -n 3)"
fi

# check FILE SHEEP DISCOVERY(0|1|star) [SCENARIO]: validates one compose file.
check() {
  local file=$1 sheep=$2 ds=$3 scen=${4:-} expect=$(( $2 + 2 ))
  [ "$ds" != 1 ] || expect=$(( expect + 1 ))
  local base resolved err
  base="$(basename "$1" .yaml)"
  resolved="$WORK/$base.resolved.yaml" err="$WORK/$base.err"
  if [ "$HAVE_COMPOSE" -eq 1 ]; then
    if ! (cd "$(dirname "$file")" && env -u HERD_DOMAIN -u HERD_IMAGE -u HERD_RUN_DIR \
          docker-compose -f "$file" config) >"$resolved" 2>"$err"; then
      fail "$(basename "$file"): docker-compose config refused it: $(head -n 5 "$err")"
      return
    fi
    local n
    n=$(cd "$(dirname "$file")" && docker-compose -f "$file" config --services 2>/dev/null | wc -l)
    [ "$n" -eq "$expect" ] || fail "$(basename "$file"): docker-compose lists $n services, expected $expect"
  else
    cp "$file" "$resolved"
  fi
  [ "$HAVE_YAML" -eq 1 ] || { echo "ok   $(basename "$file"): $expect services (docker-compose)"; return; }
  "$PYTHON" - "$resolved" "$sheep" "$ds" "$( [ "$HAVE_COMPOSE" -eq 1 ] && echo resolved || echo raw)" \
    "$scen" "$BUILD/bin/herd-static-endpoints" "$WORK" <<'EOF' || fail "$(basename "$file"): structure"
import filecmp, os, re, subprocess, sys, yaml
path, sheep, ds, raw = sys.argv[1], int(sys.argv[2]), sys.argv[3] == "1", sys.argv[4] == "raw"
star, scen, tool, work = sys.argv[3] == "star", sys.argv[5], sys.argv[6], sys.argv[7]
text = open(path).read()
if raw:  # not resolved by docker-compose: apply ${VAR:-default} with the defaults
    text = re.sub(r"\$\{(\w+)(?::?-([^}]*))?\}", lambda m: m.group(2) or "", text)
doc = yaml.safe_load(text)  # merge keys (<<) are resolved by the loader
errors = []
services = doc.get("services") or {}
expect = sheep + 2 + (1 if ds else 0)
if len(services) != expect:
    errors.append("%d services, expected %d (sheep + 2%s)" % (len(services), expect, " + 1" if ds else ""))
want = {"world", "sheepdog"} | {"sheep-%d" % i for i in range(1, sheep + 1)} | ({"discovery"} if ds else set())
if set(services) != want:
    errors.append("services %s, expected %s" % (sorted(services), sorted(want)))
def env(svc):
    e = svc.get("environment") or {}
    if isinstance(e, list):
        e = dict(x.split("=", 1) for x in e)
    return e
def full_cmd(svc):
    c = svc.get("command") or []
    return c.split() if isinstance(c, str) else [str(x) for x in c]
def cmd(svc):  # the program and its arguments, without the star's [sh, -c, SCRIPT] in front
    c = full_cmd(svc)
    return c[3:] if c[:2] == ["sh", "-c"] else c
static_checked = []
def check_star(name, svc, e):
    if str(e.get("HERD_HUB")) != "world:7399":
        errors.append(name + ": HERD_HUB %s, expected world:7399" % e.get("HERD_HUB"))
    if name != "world" and "world" not in (svc.get("depends_on") or []):
        errors.append(name + ": does not start after the world (it resolves the world's name)")
    if str(e.get("HERD_DISCOVERY")) != "static" or not e.get("HERD_STATIC_ENDPOINTS"):
        errors.append(name + ": not HERD_DISCOVERY=static with HERD_STATIC_ENDPOINTS")
        return
    c = full_cmd(svc)
    if c[:2] != ["sh", "-c"] or "herd-static-endpoints --sheep" not in c[2]:
        errors.append(name + ": the command does not write the static endpoint file first")
        return
    if static_checked or not scen or not os.access(tool, os.X_OK):
        return
    # The container's shell line with the build's tool must write the scenario's own file.
    mine, ref = os.path.join(work, "static-" + name + ".xml"), os.path.join(work, "static-ref.xml")
    env_ = dict(os.environ, HERD_QOS=str(e["HERD_QOS"]), HERD_STATIC_ENDPOINTS=mine,
                PATH=os.path.dirname(tool) + ":" + os.environ["PATH"])
    subprocess.run(["sh", "-c", c[2].replace("$$", "$").split("exec ")[0] + "true"], env=env_)
    subprocess.run([tool, "--scenario", scen, "--qos", str(e["HERD_QOS"]), "--out", ref], check=True,
                   stdout=subprocess.DEVNULL)
    if not os.path.exists(mine) or not filecmp.cmp(mine, ref, shallow=False):
        errors.append(name + ": the static endpoint file its command writes is not the scenario's")
    static_checked.append(name)
for name, svc in services.items():
    c = cmd(svc)
    if name == "discovery":
        if not c or c[0] != "fast-discovery-server":
            errors.append("discovery: command is not fast-discovery-server")
        continue
    e = env(svc)
    if str(e.get("HERD_TRANSPORT")) != "udp" or "--udp" not in c:
        errors.append(name + ": not UDP only (HERD_TRANSPORT=udp and --udp)")
    if "HERD_DOMAIN" not in e:
        errors.append(name + ": no HERD_DOMAIN")
    if ds and ":11811" not in str(e.get("ROS_DISCOVERY_SERVER", "")):
        errors.append(name + ": no ROS_DISCOVERY_SERVER")
    if not ds and "ROS_DISCOVERY_SERVER" in e:
        errors.append(name + ": ROS_DISCOVERY_SERVER without --discovery-server")
    if star:
        check_star(name, svc, e)
    elif "HERD_HUB" in e or "HERD_DISCOVERY" in e:
        errors.append(name + ": a hub or static endpoints without the star")
    nets = svc.get("networks") or []
    if "herd" not in (list(nets) if isinstance(nets, (list, dict)) else []):
        errors.append(name + ": not on the herd network")
    if name.startswith("sheep-"):
        if c[:1] != ["herd-sheep"] or "--id" not in c or c[c.index("--id") + 1] != name[6:]:
            errors.append(name + ": command %s is not herd-sheep --id %s" % (c, name[6:]))
    elif name == "sheepdog" and c[:1] != ["herd-sheepdog"]:
        errors.append("sheepdog: command %s" % c)
    elif name == "world":
        if c[:1] != ["herd-world"] or "--scenario" not in c or "--out" not in c:
            errors.append("world: command %s" % c)
        vols = svc.get("volumes") or []
        def ro(v):
            return v.get("read_only", False) if isinstance(v, dict) else str(v).endswith(":ro")
        def target(v):
            return v.get("target") if isinstance(v, dict) else str(v).split(":")[1]
        scen = c[c.index("--scenario") + 1] if "--scenario" in c else None
        out = c[c.index("--out") + 1] if "--out" in c else None
        if not any(target(v) == scen and ro(v) for v in vols):
            errors.append("world: scenario %s not mounted read-only" % scen)
        if not any(target(v) == out and not ro(v) for v in vols):
            errors.append("world: no writable run directory at %s" % out)
if errors:
    print("\n".join("  " + e for e in errors))
    sys.exit(1)
print("ok   %s: %d services (%d sheep + world + sheepdog%s)%s" % (
    path.split("/")[-1].replace(".resolved.yaml", ".yaml"), len(services), sheep, " + discovery" if ds else "",
    ", the star" + (", static endpoint file checked" if static_checked else "") if star else ""))
EOF
}

gen() {  # gen SCENARIO OUT [--discovery-server]
  local scen=$1 out=$2; shift 2
  "$GEN" "$scen" --base "$WORK" "$@" >"$out" || fail "gen-compose.sh $scen $* failed"
}

gen "$SRC/scenarios/large_formation.yaml" "$WORK/large_formation.yaml"
gen "$SRC/scenarios/large_formation.yaml" "$WORK/large_formation.discovery.yaml" --discovery-server
gen "$WORK/formation_8.yaml" "$WORK/formation_8.compose.yaml"
gen "$WORK/formation_8.yaml" "$WORK/formation_8.discovery.yaml" --discovery-server
check "$WORK/large_formation.yaml" 9 0
check "$WORK/large_formation.discovery.yaml" 9 1
check "$WORK/formation_8.compose.yaml" 8 0
check "$WORK/formation_8.discovery.yaml" 8 1

# The star: by name, and auto at 64 sheep (a generated formation, when the build has herd).
gen "$SRC/scenarios/large_formation.yaml" "$WORK/large_formation.star.yaml" --discovery star
check "$WORK/large_formation.star.yaml" 9 star "$SRC/scenarios/large_formation.yaml"
if [ -x "$BUILD/bin/herd" ] && "$BUILD/bin/herd" generate --sheep 64 --out "$WORK/sheep64.yaml" >/dev/null; then
  gen "$WORK/sheep64.yaml" "$WORK/sheep64.compose.yaml"
  check "$WORK/sheep64.compose.yaml" 64 star "$WORK/sheep64.yaml"
else
  echo "not checked: auto at 64 sheep ($BUILD/bin/herd is not built)"
fi
"$GEN" "$SRC/scenarios/open_field.yaml" --discovery broadcast >/dev/null 2>"$WORK/bad.err"
[ $? -eq 2 ] && grep -q -- "--discovery" "$WORK/bad.err" || fail "gen-compose.sh --discovery broadcast: not exit 2 naming --discovery"

# The checked-in files: open_field, as gen-compose.sh makes them now.
for variant in compose compose.discovery compose.secure; do
  flag=()
  [ "$variant" != compose.discovery ] || flag=(--discovery-server)
  [ "$variant" != compose.secure ] || flag=(--secure)
  "$GEN" "$SRC/scenarios/open_field.yaml" --base "$SRC/docker" "${flag[@]}" >"$WORK/open_field.$variant.yaml"
  # Comments aside: the header names the path the generator was given.
  if ! diff <(grep -v '^#' "$SRC/docker/$variant.yaml") <(grep -v '^#' "$WORK/open_field.$variant.yaml") >"$WORK/$variant.diff"; then
    fail "docker/$variant.yaml is not what gen-compose.sh makes (scripts/gen-compose.sh scenarios/open_field.yaml ${flag[*]} > docker/$variant.yaml): $(head -n 8 "$WORK/$variant.diff")"
  fi
  check "$SRC/docker/$variant.yaml" 4 "$( [ "$variant" = compose.discovery ] && echo 1 || echo 0)"
done

# --secure: every herd service runs with --keys and mounts its own identity folder, read-only,
# and nothing else of the keystore.
gen "$SRC/scenarios/large_formation.yaml" "$WORK/large_formation.secure.yaml" --secure
check "$WORK/large_formation.secure.yaml" 9 0
if [ "$HAVE_YAML" -eq 1 ]; then
  for f in "$WORK/large_formation.secure.yaml" "$SRC/docker/compose.secure.yaml"; do
    "$PYTHON" - "$f" <<'EOF' || fail "$(basename "$f"): keys"
import re, sys, yaml
text = re.sub(r"\$\{(\w+)(?::?-([^}]*))?\}", lambda m: m.group(2) or "", open(sys.argv[1]).read())
errors = []
for name, svc in (yaml.safe_load(text).get("services") or {}).items():
    c = [str(x) for x in svc.get("command") or []]
    if "--keys" not in c or c[c.index("--keys") + 1] != "/herd/keys":
        errors.append(name + ": no --keys /herd/keys")
    keys = [str(v) for v in svc.get("volumes") or [] if "/herd/keys" in str(v)]
    want = "/herd/keys/%s:ro" % name
    if len(keys) != 1 or not keys[0].endswith(":" + want) or not keys[0].split(":")[0].endswith("/" + name):
        errors.append(name + ": key mounts %s, expected its own folder only at %s" % (keys, want))
if errors:
    print("\n".join("  " + e for e in errors))
    sys.exit(1)
print("ok   %s: each service mounts only its own identity" % sys.argv[1].split("/")[-1])
EOF
  done
fi

echo
if [ "$FAILED" -ne 0 ]; then echo "compose test: FAILED"; exit 1; fi
echo "compose test: passed"
