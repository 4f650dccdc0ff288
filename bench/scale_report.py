#!/usr/bin/python3
"""The scale benchmark's report: a table of every size, the targets, scale.csv and scale.png.

Usage: scale_report.py OUT_DIR N [N ...]   (OUT_DIR holds runN/ and localN/ from bench/scale.sh)
Exit status: 0 when every target is met, 1 otherwise.
"""
import csv
import json
import os
import re
import sys


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def lost_events(run_dir):
    try:
        with open(os.path.join(run_dir, "events.log")) as f:
            return sum(1 for line in f if "agent lost:" in line)
    except OSError:
        return None


def tries_of(out, n):
    """The run directories of every try at n sheep: runN, then runN.2, runN.3, ..."""
    dirs = [os.path.join(out, "run%d" % n)]
    k = 2
    while os.path.isdir(os.path.join(out, "run%d.%d" % (n, k))):
        dirs.append(os.path.join(out, "run%d.%d" % (n, k)))
        k += 1
    return dirs


def started(summary):
    """A try started when the world ticked: it has a startup time and a real-time factor."""
    return bool(summary) and summary.get("startup_s") is not None and bool(summary.get("real_time_factor"))


def percentile(values, q):
    v = sorted(values)
    return v[min(len(v) - 1, int(round(q * (len(v) - 1))))] if v else None


def starts_for(out, n):
    """How many tries started, their startup p50 / max, lost agents in all tries, and RTF p50."""
    runs = [(d, load(os.path.join(d, "summary.json"))) for d in tries_of(out, n)]
    ok = [(d, s) for d, s in runs if started(s)]
    startups = [s["startup_s"] for _, s in ok]
    lost = [lost_events(d) for d, _ in runs]
    return {
        "tries": len(runs),
        "started": len(ok),
        "startup_p50_s": percentile(startups, 0.5),
        "startup_max_s": max(startups) if startups else None,
        "lost_in_all_tries": sum(x for x in lost if x is not None),
        "real_time_factor_p50": percentile([s["real_time_factor"] for _, s in ok], 0.5),
        # Fast DDS 2.9.1's lease check of a participant that is being removed (PDP.cpp assertion)
        "aborted_after_start": sum(1 for _, s in ok if "signal 6" in str(s.get("failure", ""))),
    }


def row_for(out, n):
    s = load(os.path.join(out, "run%d" % n, "summary.json")) or {}
    local = load(os.path.join(out, "local%d" % n, "summary.json")) or {}
    procs = s.get("processes", {}) or {}
    sheep_rss = [p.get("peak_rss_kb", 0) / 1024.0 for name, p in procs.items() if re.fullmatch(r"sheep-\d+", name)]
    tick = s.get("tick_rtt_us", {}) or {}
    return {
        "sheep": n,
        "ended": s.get("failure") or s.get("end_reason", "no summary"),
        "discovery": s.get("discovery", ""),
        "startup_s": s.get("startup_s"),
        "tick_rtt_p50_ms": tick.get("p50", 0) / 1e3 if tick else None,
        "tick_rtt_p99_ms": tick.get("p99", 0) / 1e3 if tick else None,
        "real_time_factor": s.get("real_time_factor"),
        "cpu_per_tick_ms": s.get("cpu_per_tick_ms"),
        "context_switches_per_tick": s.get("context_switches_per_tick"),
        "sheep_peak_rss_mib": max(sheep_rss) if sheep_rss else None,
        "lost_events": lost_events(os.path.join(out, "run%d" % n)),
        "commands_missed": s.get("commands_missed"),
        "in_process_real_time_factor": local.get("real_time_factor"),
        **starts_for(out, n),
    }


def fmt(x, spec="{:.2f}"):
    return "n/a" if x is None else spec.format(x)


def main():
    out, sizes = sys.argv[1], [int(n) for n in sys.argv[2:]]
    rows = [row_for(out, n) for n in sizes]

    print()
    print("| sheep | startup s | tick rtt p50 / p99 ms | real-time factor | CPU ms / tick | ctx switches / tick "
          "| sheep peak RSS MiB | lost | in-process RTF | discovery |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|")
    for r in rows:
        print("| %d | %s | %s / %s | %s | %s | %s | %s | %s | %s | %s |" % (
            r["sheep"], fmt(r["startup_s"]), fmt(r["tick_rtt_p50_ms"]), fmt(r["tick_rtt_p99_ms"]),
            fmt(r["real_time_factor"]), fmt(r["cpu_per_tick_ms"]), fmt(r["context_switches_per_tick"], "{:.0f}"),
            fmt(r["sheep_peak_rss_mib"], "{:.1f}"), r["lost_events"], fmt(r["in_process_real_time_factor"], "{:.0f}"),
            r["discovery"].split(" (")[0]))

    print()
    print("| sheep | started / tries | startup p50 / max s | lost (all tries) | real-time factor p50 | "
          "world aborted after the start |")
    print("|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        print("| %d | %d / %d | %s / %s | %d | %s | %d |" % (
            r["sheep"], r["started"], r["tries"], fmt(r["startup_p50_s"]), fmt(r["startup_max_s"]),
            r["lost_in_all_tries"], fmt(r["real_time_factor_p50"]), r["aborted_after_start"]))

    by_n = {r["sheep"]: r for r in rows}
    targets = []

    def target(name, value, ok):
        targets.append((name, value, bool(ok)))

    for n, startup, rtf in ((64, 5.0, 2.0), (100, 15.0, 1.0)):
        r = by_n.get(n)
        if r is None:
            continue
        target("%d sheep: %d of %d tries started" % (n, r["started"], r["tries"]), r["started"],
               r["started"] == r["tries"])
        target("%d sheep: startup max <= %.0f s" % (n, startup), r["startup_max_s"],
               r["startup_max_s"] is not None and r["startup_max_s"] <= startup)
        target("%d sheep: real-time factor p50 >= %.0f" % (n, rtf), r["real_time_factor_p50"],
               r["real_time_factor_p50"] is not None and r["real_time_factor_p50"] >= rtf)
    if 4 in by_n and 64 in by_n:
        a, b = by_n[4]["cpu_per_tick_ms"], by_n[64]["cpu_per_tick_ms"]
        ratio = b / a if a and b else None
        target("CPU per tick at 64 sheep <= 20 x at 4", ratio, ratio is not None and ratio <= 20.0)
    for r in rows:
        if r["sheep"] > 100:
            continue  # past the targets: run once to show where the next limit is
        target("%d sheep: each sheep peak RSS <= 25 MB" % r["sheep"], r["sheep_peak_rss_mib"],
               r["sheep_peak_rss_mib"] is not None and r["sheep_peak_rss_mib"] * 1.048576 <= 25.0)
        target("%d sheep: no lost event in any try" % r["sheep"], r["lost_in_all_tries"], r["lost_in_all_tries"] == 0)

    print()
    print("== targets ==")
    for name, value, ok in targets:
        print("  %-4s %-44s (%s)" % ("PASS" if ok else "FAIL", name, fmt(value)))
    all_ok = all(ok for _, _, ok in targets)
    print("overall: " + ("PASS" if all_ok else "FAIL"))

    with open(os.path.join(out, "scale.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    plot(out, rows)
    print("outputs   %s/scale.csv, %s/scale.png" % (out, out))
    return 0 if all_ok else 1


def plot(out, rows):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = [r for r in rows if r["real_time_factor"]]
    if not ok:
        return
    n = [r["sheep"] for r in ok]
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2))
    first = ok[0]
    left.loglog(n, [r["real_time_factor"] for r in ok], "o-", label="separate processes (DDS)")
    local = [r for r in ok if r["in_process_real_time_factor"]]
    if local:
        left.loglog([r["sheep"] for r in local], [r["in_process_real_time_factor"] for r in local], "s--",
                    label="one process, no DDS")
    left.loglog(n, [first["real_time_factor"] * first["sheep"] / k for k in n], ":", color="grey",
                label="linear growth from N=%d" % first["sheep"])
    left.set_xlabel("sheep")
    left.set_ylabel("real-time factor")
    left.legend()
    left.grid(True, which="both", alpha=0.3)
    for key, style, label in (("tick_rtt_p50_ms", "o-", "tick round trip p50"),
                              ("cpu_per_tick_ms", "s-", "CPU per tick, all processes")):
        pts = [r for r in ok if r[key]]
        if not pts:
            continue
        right.loglog([r["sheep"] for r in pts], [r[key] for r in pts], style, label=label)
        right.loglog([r["sheep"] for r in pts], [pts[0][key] * r["sheep"] / pts[0]["sheep"] for r in pts], ":",
                     color="grey")
    right.set_xlabel("sheep")
    right.set_ylabel("ms")
    right.set_title("dotted: linear growth from the smallest N", fontsize=9)
    right.legend()
    right.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "scale.png"), dpi=110)


if __name__ == "__main__":
    sys.exit(main())
