# Shared by the netns ctests (netns_test.sh, netns_star_test.sh): the skip checks, one run of
# scripts/netns-cluster.sh with its leftover check, and checks on its summary.json.
# The caller sets SRC and BUILD, then calls netns_setup WORKNAME.

CLUSTER="$SRC/scripts/netns-cluster.sh"
PYTHON=/usr/bin/python3
[ -x "$PYTHON" ] || PYTHON="$(command -v python3)"

skip() { echo "SKIP: $*"; exit 77; }

# netns_setup NAME: exits 77 when namespaces cannot be made here; a fresh $BUILD/test-runs/NAME.
netns_setup() {
  [ "$(id -u)" -eq 0 ] || skip "network namespaces need root (uid $(id -u))"
  command -v ip >/dev/null 2>&1 || skip "no 'ip' command (iproute2)"
  probe="herdt$$-probe"
  ip netns add "$probe" 2>/dev/null || skip "cannot create a network namespace ('ip netns add' failed)"
  ip netns del "$probe"
  command -v nft >/dev/null 2>&1 || skip "nftables (nft) is not installed: the loss and discovery-server runs need it"
  WORK="$BUILD/test-runs/$1"
  rm -rf "$WORK"
  mkdir -p "$WORK"
}

FAILED=0
fail() { echo "FAIL: $*"; FAILED=1; }

# cluster NAME TIMEOUT ARGS...: one run into $WORK/NAME; sets RC. Exits 77 when the script skips.
cluster() {
  local name=$1 limit=$2; shift 2
  echo
  echo "=== $name: netns-cluster.sh $* ==="
  # TERM (not KILL) at the limit, so the script's trap removes its namespaces (67 of them take
  # some 10 s at 64 sheep).
  timeout -s TERM -k 60 "$limit" "$CLUSTER" "$@" --build "$BUILD" --out "$WORK/$name" \
    2>&1 | tee "$WORK/$name.out"
  RC=${PIPESTATUS[0]}
  if [ "$RC" -eq 77 ]; then
    [ "$FAILED" -eq 0 ] || { fail "$name: skipped after earlier failures"; exit 1; }
    skip "netns-cluster.sh skipped: $(grep -m1 SKIP "$WORK/$name.out")"
  fi
  [ "$RC" -ne 124 ] || fail "$name: still running after $limit s (stopped)"
  local prefix
  prefix="$(sed -n 's/.*(prefix \(herd[0-9]*-\)).*/\1/p' "$WORK/$name.out" | head -n 1)"
  if [ -n "$prefix" ] && ip netns list | awk '{print $1}' | grep -q "^$prefix"; then
    fail "$name: namespaces left behind: $(ip netns list | awk '{print $1}' | grep "^$prefix" | tr '\n' ' ')"
  fi
}

# check_summary NAME PYTHON-CONDITION MESSAGE: evaluates the condition on summary.json (as s).
check_summary() {
  local name=$1 cond=$2 msg=$3 file="$WORK/$1/summary.json"
  [ -f "$file" ] || { fail "$name: no summary.json"; return; }
  "$PYTHON" - "$file" "$cond" <<'EOF' || fail "$name: $msg"
import json, sys
s = json.load(open(sys.argv[1]))
def get(*keys):
    v = s
    for k in keys:
        if not isinstance(v, dict) or k not in v:
            sys.exit("summary.json has no " + ".".join(keys))
        v = v[k]
    return v
ok = eval(sys.argv[2])
if not ok:
    sys.exit(1)
EOF
}

