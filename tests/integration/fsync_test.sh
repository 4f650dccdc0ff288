#!/bin/bash
# summary.json and checkpoint.json of a real run over DDS reach the disk: each is written to
# NAME.tmp, the .tmp flushed (fsync), renamed to NAME, and then its directory flushed, by the world
# and by herd run alike. The calls are seen through an LD_PRELOAD shim (fsync_shim.c) that logs
# each fsync and rename of every process of the run and passes it on: strace would see the same,
# but a run traced with ptrace crawls (a tick a second over DDS), and the shim costs nothing.
#
# Usage: fsync_test.sh HERD_EXE SHIM_SO SOURCE_DIR OUT_DIR DOMAIN
set -u
herd=$1 shim=$2 src=$3 out=$4 domain=$5
python=/usr/bin/python3
rm -rf "$out"
mkdir -p "$out"
out=$(cd "$out" && pwd -P)
run="$out/run"
LD_PRELOAD="$shim" HERD_FSYNC_LOG="$out/calls.log" \
  "$herd" run "$src/scenarios/open_field.yaml" --out "$run" --domain "$domain" --no-plot > "$out/herd.log" 2>&1
rc=$?
[ "$rc" -eq 0 ] || { echo "FAIL: herd run exited $rc: $(tail -5 "$out/herd.log")"; exit 1; }
[ -s "$out/calls.log" ] || { echo "FAIL: the shim logged nothing (LD_PRELOAD not in force?)"; exit 1; }
"$python" - "$out/calls.log" "$run" <<'PY'
import sys
log, run = sys.argv[1], sys.argv[2]
calls = [line.rstrip("\n").split(" ") for line in open(log)]
failures = 0
for name in ("summary.json", "checkpoint.json"):
    tmp, final = f"{run}/{name}.tmp", f"{run}/{name}"
    # Per process, in its order: fsync of the .tmp, the rename to NAME, then fsync of the directory.
    renames = good = 0
    for pid in sorted({c[0] for c in calls}):
        flushed = pending = False
        for _, what, *args in (c for c in calls if c[0] == pid):
            if what == "fsync" and args == [tmp]:
                flushed = True
            elif what == "rename" and args == [tmp, final]:
                renames += 1
                flushed, pending = False, flushed
            elif what == "fsync" and args == [run] and pending:
                good, pending = good + 1, False
    if renames == 0 or good != renames:
        print(f"FAIL: {name}: {good} of its {renames} writes flushed {tmp}, renamed it, then flushed {run}")
        failures += 1
    else:
        print(f"ok: {name}: all {good} writes flushed the file, renamed it, then flushed the directory")
sys.exit(1 if failures else 0)
PY
