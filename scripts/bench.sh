#!/usr/bin/env bash
# The herd benchmark, in one run on this machine:
#   (a) herd-pingpong: the bare Fast DDS round trip between two processes (project glue and QoS),
#   (b) `herd run scenarios/open_field.yaml` in lockstep,
#   (c) a table, the targets (PASS/FAIL each) and $BUILD_DIR/bench-results.json,
#   (d) the same run secure and plain (bench/secure_overhead.sh), and with a viewer attached and
#       without (bench/viewer_overhead.sh), and the cost of the world's checkpoints
#       (bench/checkpoint_cost.sh), a plan in simulated time against none
#       (bench/simtime_overhead.sh), each against its target, and open_field with sheep 4 as the
#       C++ SDK example and in Python against the all-herd run (bench/sdk.sh).
# `bench.sh --scale` runs the scale benchmark instead (bench/scale.sh: 4 to 100 sheep).
# `bench.sh --strategies` runs the strategy benchmark instead (bench/strategies.sh: every sheepdog
# strategy on the shipped scenarios and on generated hard maps, in-process).
# `bench.sh --sdk` runs only the SDK benchmark (bench/sdk.sh: open_field with sheep 4 as the C++
# SDK example against the all-herd run; bench.sh's default run includes it).
# Exit status: 0 when every target is met, 1 otherwise (or when a step failed); 2 an unknown option.
#
# Environment: BUILD_DIR (default build), BENCH_TARGETS (the five binaries; "all": everything),
# PINGPONG_DOMAIN (150), RUN_DOMAIN (151),
# PINGPONG_SAMPLES (5000), PINGPONG_WARMUP (200), SCENARIO (scenarios/open_field.yaml).
set -euo pipefail
if [ "${1:-}" = --scale ]; then shift; exec "$(dirname "${BASH_SOURCE[0]}")/../bench/scale.sh" "$@"; fi
if [ "${1:-}" = --strategies ]; then shift; exec "$(dirname "${BASH_SOURCE[0]}")/../bench/strategies.sh" "$@"; fi
if [ "${1:-}" = --sdk ]; then shift; exec "$(dirname "${BASH_SOURCE[0]}")/../bench/sdk.sh" "$@"; fi
# Anything else would have started the whole benchmark (minutes of a busy machine) unasked.
case "${1:-}" in
  "") ;;
  -h|--help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;;
  *) echo "bench.sh: unknown option '$1' (expected --scale, --strategies, --sdk or none; see --help)" >&2; exit 2 ;;
esac

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
BUILD_DIR="${BUILD_DIR:-build}"
case "$BUILD_DIR" in /*) ;; *) BUILD_DIR="$ROOT/$BUILD_DIR" ;; esac
PINGPONG_DOMAIN="${PINGPONG_DOMAIN:-150}"
RUN_DOMAIN="${RUN_DOMAIN:-151}"
PINGPONG_SAMPLES="${PINGPONG_SAMPLES:-5000}"
PINGPONG_WARMUP="${PINGPONG_WARMUP:-200}"
SCENARIO="${SCENARIO:-scenarios/open_field.yaml}"
PYTHON=/usr/bin/python3
[ -x "$PYTHON" ] || PYTHON="$(command -v python3)"

shm_clean() { if command -v fastdds >/dev/null 2>&1; then fastdds shm clean >/dev/null 2>&1 || true; fi; }

PONG_PID=""
cleanup() {
  if [ -n "$PONG_PID" ] && kill -0 "$PONG_PID" 2>/dev/null; then
    kill -TERM "$PONG_PID" 2>/dev/null || true
    wait "$PONG_PID" 2>/dev/null || true
  fi
  shm_clean
}
trap cleanup EXIT

# --- machine ------------------------------------------------------------------------------------
CPU_MODEL="$(grep -m1 '^model name' /proc/cpuinfo 2>/dev/null | sed 's/^model name[[:space:]]*:[[:space:]]*//' || true)"
[ -n "$CPU_MODEL" ] || CPU_MODEL="$(uname -m)"
NPROC="$(nproc)"
KERNEL="$(uname -sr)"
echo "== herd benchmark =="
echo "machine   $NPROC CPUs, $CPU_MODEL"
echo "kernel    $KERNEL"
LOAD_START="$(cut -d' ' -f1-3 /proc/loadavg)"
echo "load      $LOAD_START (1/5/15 min)"
# Two cores are shared by six herd processes: anything else busy skews every figure below.
cpu_busy_pct() {  # share of all CPUs busy over one second, from /proc/stat
  local a b
  a=($(head -1 /proc/stat)); sleep 1; b=($(head -1 /proc/stat))
  local idle=$(( (b[4] + b[5]) - (a[4] + a[5]) )) total=0 i
  for i in 1 2 3 4 5 6 7 8; do total=$(( total + b[i] - a[i] )); done
  [ "$total" -gt 0 ] && echo $(( 100 * (total - idle) / total )) || echo 0
}
BUSY_START="$(cpu_busy_pct)"
echo "busy      ${BUSY_START}% of the CPUs over the last second, before the benchmark"
OTHERS="$(ps -eo pcpu=,comm= --sort=-pcpu | awk '$1 >= 20 && $2 != "ps" {printf "%s%s (%s%%)", sep, $2, $1; sep=", "}')"
if [ "$BUSY_START" -ge 10 ] || [ -n "$OTHERS" ]; then
  echo "warning   the machine is not idle${OTHERS:+ ($OTHERS)}: the figures below will be skewed"
fi
echo "build     $BUILD_DIR"
echo

shm_clean

# --- build --------------------------------------------------------------------------------------
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  echo "-- configuring $BUILD_DIR"
  cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo >"$BUILD_DIR.configure.log" 2>&1 ||
    { cat "$BUILD_DIR.configure.log"; exit 1; }
  rm -f "$BUILD_DIR.configure.log"
fi
# Only what the benchmark runs (a no-op when up to date); BENCH_TARGETS=all builds everything.
BENCH_TARGETS="${BENCH_TARGETS:-herd herd-world herd-sheep herd-sheepdog herd-pingpong}"
TARGET_ARGS=()
[ "$BENCH_TARGETS" = all ] || TARGET_ARGS=(--target $BENCH_TARGETS)
echo "-- building (cmake --build -j2 ${TARGET_ARGS[*]})"
BUILD_LOG="$(mktemp)"
if ! cmake --build "$BUILD_DIR" -j2 "${TARGET_ARGS[@]}" >"$BUILD_LOG" 2>&1; then
  tail -n 40 "$BUILD_LOG"; rm -f "$BUILD_LOG"; echo "build failed"; exit 1
fi
rm -f "$BUILD_LOG"
BIN="$BUILD_DIR/bin"
for b in herd herd-world herd-sheep herd-sheepdog herd-pingpong; do
  [ -x "$BIN/$b" ] || { echo "missing $BIN/$b after the build"; exit 1; }
done

STAMP="$(date +%Y%m%d-%H%M%S)"
WORK="$BUILD_DIR/bench-runs/$STAMP"
mkdir -p "$WORK"

# --- (a) ping-pong ------------------------------------------------------------------------------
echo "-- ping-pong: $PINGPONG_WARMUP warm-up + $PINGPONG_SAMPLES round trips on domain $PINGPONG_DOMAIN"
"$BIN/herd-pingpong" --role pong --domain "$PINGPONG_DOMAIN" --log-level warn 2>"$WORK/pong.log" &
PONG_PID=$!
PING_RC=0
"$BIN/herd-pingpong" --role ping --domain "$PINGPONG_DOMAIN" --samples "$PINGPONG_SAMPLES" \
  --warmup "$PINGPONG_WARMUP" --log-level warn >"$WORK/pingpong.json" 2>"$WORK/ping.log" || PING_RC=$?
# pong leaves on ping's "done"; if ping failed, it would otherwise wait for its idle timeout.
[ "$PING_RC" -eq 0 ] || kill -TERM "$PONG_PID" 2>/dev/null || true
PONG_RC=0
wait "$PONG_PID" || PONG_RC=$?
PONG_PID=""
if [ "$PING_RC" -ne 0 ]; then
  echo "   ping failed (exit $PING_RC):"; sed 's/^/   /' "$WORK/ping.log" "$WORK/pong.log"
fi
[ "$PONG_RC" -eq 0 ] || echo "   pong ended with exit $PONG_RC (see $WORK/pong.log)"

# --- (b) the world in lockstep ------------------------------------------------------------------
RUN_DIR="$WORK/open_field"
echo "-- herd run $SCENARIO --mode lockstep on domain $RUN_DOMAIN (log: $WORK/herd-run.log)"
RUN_RC=0
"$BIN/herd" run "$SCENARIO" --mode lockstep --out "$RUN_DIR" --domain "$RUN_DOMAIN" --no-plot \
  --log-level warn --agent-log-level warn >"$WORK/herd-run.log" 2>&1 || RUN_RC=$?
echo "   herd run exit status $RUN_RC"
echo

shm_clean

# --- (c) table, targets, JSON -------------------------------------------------------------------
set +e
STATUS=0
LOAD_END="$(cut -d' ' -f1-3 /proc/loadavg)"
BENCH_BUSY="$BUSY_START" BENCH_LOAD_START="$LOAD_START" BENCH_LOAD_END="$LOAD_END" BENCH_OTHERS="$OTHERS" \
BENCH_NPROC="$NPROC" BENCH_CPU="$CPU_MODEL" BENCH_KERNEL="$KERNEL" BENCH_PING_RC="$PING_RC" \
BENCH_PONG_RC="$PONG_RC" BENCH_RUN_RC="$RUN_RC" BENCH_WORK="$WORK" BENCH_RUN_DIR="$RUN_DIR" \
BENCH_SCENARIO="$SCENARIO" BENCH_PP_DOMAIN="$PINGPONG_DOMAIN" BENCH_RUN_DOMAIN="$RUN_DOMAIN" \
"$PYTHON" - "$WORK/pingpong.json" "$RUN_DIR/summary.json" "$BUILD_DIR/bench-results.json" <<'PY' || STATUS=$?
import json, os, re, sys

pp_file, summary_file, out_file = sys.argv[1:4]
E = os.environ
machine = {"nproc": int(E["BENCH_NPROC"]), "cpu_model": E["BENCH_CPU"], "kernel": E["BENCH_KERNEL"],
           "loadavg_start": E["BENCH_LOAD_START"], "loadavg_end": E["BENCH_LOAD_END"],
           "cpu_busy_pct_before": int(E["BENCH_BUSY"]),
           "busy_processes_at_start": E["BENCH_OTHERS"]}
steps = {"pingpong_exit": int(E["BENCH_PING_RC"]), "pong_exit": int(E["BENCH_PONG_RC"]),
         "herd_run_exit": int(E["BENCH_RUN_RC"]), "work_dir": E["BENCH_WORK"],
         "run_dir": E["BENCH_RUN_DIR"], "scenario": E["BENCH_SCENARIO"],
         "pingpong_domain": int(E["BENCH_PP_DOMAIN"]), "run_domain": int(E["BENCH_RUN_DOMAIN"])}

def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None

pp = load(pp_file)
s = load(summary_file)
problems = []
if pp is None or "p50_us" not in pp:
    problems.append("no ping-pong result (" + pp_file + ")")
    pp = pp or {}
if s is None:
    problems.append("no summary.json (" + summary_file + ")")
    s = {}
elif "failure" in s:
    problems.append("herd run failed: " + str(s["failure"]))

def get(d, *keys):
    for k in keys:
        if not isinstance(d, dict) or k not in d:
            return None
        d = d[k]
    return d

pp50, pp99 = pp.get("p50_us"), pp.get("p99_us")
t50, t99 = get(s, "tick_rtt_us", "p50"), get(s, "tick_rtt_us", "p99")
r50, r99 = get(s, "rtt_us", "p50"), get(s, "rtt_us", "p99")
rtf = s.get("real_time_factor")
ratio = (t50 / pp50) if (t50 and pp50) else None
procs = s.get("processes", {}) or {}
rss_mb = {name: p.get("peak_rss_kb", 0) / 1024.0 for name, p in sorted(procs.items())}

def f(x, fmt="{:.1f}"):
    return "n/a" if x is None else fmt.format(x)

print("== results ==")
print("{:<40} {:>10} {:>10}".format("round trip (us)", "p50", "p99"))
print("{:<40} {:>10} {:>10}".format("bare ping-pong (%s samples)" % pp.get("samples", "?"), f(pp50), f(pp99)))
print("{:<40} {:>10} {:>10}".format("world per tick (tick_rtt_us, %s ticks)" % get(s, "tick_rtt_us", "samples"), f(t50), f(t99)))
print("{:<40} {:>10} {:>10}".format("world per agent (rtt_us)", f(r50), f(r99)))
print()
print("{:<40} {:>10}".format("ratio tick p50 / ping-pong p50", f(ratio, "{:.2f}")))
print("{:<40} {:>10}".format("real-time factor", f(rtf)))
print("{:<40} {:>10}".format("sim / wall time (s)", "%s / %s" % (f(s.get("sim_time_s"), "{:.2f}"), f(s.get("wall_time_s"), "{:.2f}"))))
print("{:<40} {:>10}".format("end", str(s.get("end_reason", "n/a"))))
print("{:<40} {:>10}".format("commands missed / late", "%s / %s" % (s.get("commands_missed", "n/a"), s.get("commands_late", "n/a"))))
print("peak RSS (MiB, wait4 ru_maxrss)")
for name, mb in rss_mb.items():
    print("  {:<38} {:>10.1f}".format(name, mb))
print()

targets = []
def target(name, ok, value, limit):
    targets.append({"target": name, "pass": bool(ok), "value": value, "limit": limit})

target("per-tick round trip p50 <= 2 x ping-pong p50", ratio is not None and ratio <= 2.0, ratio, 2.0)
target("real-time factor >= 20", rtf is not None and rtf >= 20.0, rtf, 20.0)
sheep = {n: v for n, v in rss_mb.items() if re.fullmatch(r"sheep-\d+", n)}
if not sheep:
    target("each sheep peak RSS <= 40 MiB", False, None, 40.0)
for name, mb in sheep.items():
    target("%s peak RSS <= 40 MiB" % name, mb <= 40.0, mb, 40.0)

print("== targets ==")
for t in targets:
    v = t["value"]
    print("  {:<4} {:<46} ({})".format("PASS" if t["pass"] else "FAIL", t["target"], f(v, "{:.2f}")))
for p in problems:
    print("  FAIL " + p)
all_ok = all(t["pass"] for t in targets) and not problems
print("overall: " + ("PASS" if all_ok else "FAIL"))

result = {
    "machine": machine,
    "steps": steps,
    "pingpong": pp,
    "world": {k: s.get(k) for k in ("scenario", "mode", "end_reason", "reached_goal", "exit_code",
                                     "sim_time_s", "wall_time_s", "real_time_factor", "ticks",
                                     "warmup_ticks", "commands_missed", "commands_late",
                                     "rtt_us", "tick_rtt_us", "agent_us", "failure")},
    "ratio_tick_p50_over_pingpong_p50": ratio,
    "peak_rss_mib": rss_mb,
    "processes": procs,
    "targets": targets,
    "problems": problems,
    "pass": all_ok,
}
os.makedirs(os.path.dirname(out_file), exist_ok=True)
with open(out_file + ".tmp", "w") as fo:
    json.dump(result, fo, indent=2)
    fo.write("\n")
os.replace(out_file + ".tmp", out_file)
print("results   " + out_file)
sys.exit(0 if all_ok else 1)
PY

# What the other features cost the same run, each against its own target.
echo
echo "== DDS Security (bench/secure_overhead.sh) =="
"$ROOT/bench/secure_overhead.sh" --build "$BUILD_DIR" || STATUS=1
echo
echo "== a viewer attached (bench/viewer_overhead.sh) =="
"$ROOT/bench/viewer_overhead.sh" --build "$BUILD_DIR" --domain "$RUN_DOMAIN" || STATUS=1
echo
echo "== world checkpoints (bench/checkpoint_cost.sh) =="
"$ROOT/bench/checkpoint_cost.sh" --build "$BUILD_DIR" --domain "$RUN_DOMAIN" || STATUS=1
echo
echo "== links in simulated time (bench/simtime_overhead.sh) =="
"$ROOT/bench/simtime_overhead.sh" --build "$BUILD_DIR" --domain "$RUN_DOMAIN" || STATUS=1

echo
echo "== an agent of your own (bench/sdk.sh) =="
"$ROOT/bench/sdk.sh" --build "$BUILD_DIR" --domain "$RUN_DOMAIN" || STATUS=1
exit "$STATUS"
