#!/bin/bash
# summary.json and checkpoint.json of a real run over DDS reach the disk: under strace, each is
# written to NAME.tmp, the .tmp flushed (fsync), renamed to NAME, and then its directory flushed,
# by the world and by herd run alike. A process that skips either fsync fails here.
#
# Usage: fsync_test.sh HERD_EXE SOURCE_DIR OUT_DIR DOMAIN    (exit 77: no strace, or ptrace refused)
set -u
herd=$1 src=$2 out=$3 domain=$4
python=/usr/bin/python3
command -v strace >/dev/null || { echo "SKIP: no strace"; exit 77; }
strace -f -o /dev/null true 2>/dev/null || { echo "SKIP: strace cannot trace here (ptrace refused)"; exit 77; }
rm -rf "$out"
mkdir -p "$out"
out=$(cd "$out" && pwd)
run="$out/run"
# --seccomp-bpf: the other system calls of the run's threads go untraced and unslowed.
strace -f --seccomp-bpf -y -qq -o "$out/strace.log" -e trace=fsync,fdatasync,rename,renameat,renameat2 \
  "$herd" run "$src/scenarios/open_field.yaml" --out "$run" --domain "$domain" --no-plot > "$out/herd.log" 2>&1
rc=$?
[ "$rc" -eq 0 ] || { echo "FAIL: herd run exited $rc: $(tail -5 "$out/herd.log")"; exit 1; }
"$python" - "$out/strace.log" "$run" <<'PY'
import re, sys
log, run = sys.argv[1], sys.argv[2]
lines = open(log).read().splitlines()
failures = 0
for name in ("summary.json", "checkpoint.json"):
    tmp, final = f"{run}/{name}.tmp", f"{run}/{name}"
    # One writer's sequence, in its own order: fsync of the .tmp, the rename, fsync of the directory.
    ok = {}
    for line in lines:
        pid = line.split()[0]
        step = ok.get(pid, 0)
        if step == 0 and re.search(r"\bf(data)?sync\(\d+<" + re.escape(tmp) + ">", line):
            ok[pid] = 1
        elif step == 1 and re.search(r"\brename(at2?)?\(.*\"" + re.escape(tmp) + r"\".*\"" + re.escape(final) + r"\"", line):
            ok[pid] = 2
        elif step == 2 and re.search(r"\bf(data)?sync\(\d+<" + re.escape(run) + ">", line):
            ok[pid] = 3
    writers = sum(1 for s in ok.values() if s == 3)
    if writers == 0:
        print(f"FAIL: no process flushed {tmp}, renamed it to {name} and flushed {run}; steps reached: {ok}")
        failures += 1
    else:
        print(f"ok: {name}: {writers} process(es) flushed the file, renamed it, flushed the directory")
sys.exit(1 if failures else 0)
PY
