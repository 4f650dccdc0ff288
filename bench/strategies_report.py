#!/usr/bin/env python3
"""The strategy benchmark's report: reads OUT/runs/STRATEGY/KIND-NAME/summary.json, prints the table
per strategy and map kind, writes OUT/strategies.csv and OUT/strategies.png, checks the targets."""
import csv
import json
import os
import sys

FIELDS = ["strategy", "kind", "scenario", "reached_goal", "end_reason", "sim_time_s", "path_length_m",
          "time_per_m", "dog_travel_m", "max_distortion", "mean_distortion", "contacts", "stalled", "blocked"]
BLOCKED = "the formation cannot be pushed on"


def load(out):
    rows = []
    runs = os.path.join(out, "runs")
    for strategy in sorted(os.listdir(runs)):
        sdir = os.path.join(runs, strategy)
        if not os.path.isdir(sdir):
            continue
        for run in sorted(os.listdir(sdir)):
            path = os.path.join(sdir, run, "summary.json")
            if not os.path.isfile(path):
                continue
            with open(path) as f:
                s = json.load(f)
            kind, name = run.split("-", 1)
            t, L = s.get("sim_time_s", 0.0), s.get("path_length_m", 0.0)
            rows.append({"strategy": strategy, "kind": kind, "scenario": name,
                         "reached_goal": bool(s.get("reached_goal")), "end_reason": s.get("end_reason", ""),
                         "sim_time_s": t, "path_length_m": L, "time_per_m": t / L if L > 0 else 0.0,
                         "dog_travel_m": s.get("dog_travel_m", 0.0), "max_distortion": s.get("max_distortion", 0.0),
                         "mean_distortion": s.get("mean_distortion", 0.0), "contacts": s.get("contacts", 0),
                         "stalled": "stalled" in s.get("end_reason", ""),
                         "blocked": s.get("end_reason", "") == BLOCKED})
    return rows


def mean(xs):
    return sum(xs) / len(xs) if xs else float("nan")


def table(rows):
    print("\n%-8s %-8s %5s %8s %9s %8s %9s %9s %9s %8s %6s %7s" % (
        "strategy", "maps", "runs", "success", "time s", "s/m", "dog m", "max dist", "mean dist", "contacts", "stalls",
        "blocked"))
    groups = sorted({(r["strategy"], r["kind"]) for r in rows}, key=lambda g: (g[1], g[0]))
    for strategy, kind in groups:
        g = [r for r in rows if r["strategy"] == strategy and r["kind"] == kind]
        ok = [r for r in g if r["reached_goal"]]
        print("%-8s %-8s %5d %7.1f%% %9.2f %8.2f %9.1f %9.4f %9.4f %8d %6d %7d" % (
            strategy, kind, len(g), 100.0 * len(ok) / len(g), mean([r["sim_time_s"] for r in ok]),
            mean([r["time_per_m"] for r in ok]), mean([r["dog_travel_m"] for r in g]),
            max(r["max_distortion"] for r in g), mean([r["mean_distortion"] for r in g]),
            sum(r["contacts"] for r in g), sum(r["stalled"] for r in g), sum(r["blocked"] for r in g)))
    print("(time, s/m: over the runs that reached the goal; dog m, mean dist: over all; max dist: the worst run;")
    print(" blocked: ended early, no push moves the formation on; counted as not reached)")


def targets(rows):
    """docs/strategies.md: routed >= 90 % on the hard maps with 0 contacts and max distortion <= 0.05;
    on every shipped scenario goal reached, 0 contacts, distortion <= 0.05, >= 1.5x faster than paper."""
    ok = True
    hard = [r for r in rows if r["strategy"] == "routed" and r["kind"] == "hard"]
    if hard:
        rate = sum(r["reached_goal"] for r in hard) / len(hard)
        contacts = sum(r["contacts"] for r in hard)
        worst = max(r["max_distortion"] for r in hard)
        for label, good, detail in [
                ("routed success on hard maps >= 90 %", rate >= 0.9, "%.1f %%" % (100 * rate)),
                ("routed contacts on hard maps == 0", contacts == 0, "%d" % contacts),
                ("routed max distortion on hard maps <= 0.05", worst <= 0.05, "%.4f" % worst)]:
            print("%s  %-50s %s" % ("PASS" if good else "FAIL", label, detail))
            ok &= good
    paper = {r["scenario"]: r for r in rows if r["strategy"] == "paper" and r["kind"] == "shipped"}
    for r in [r for r in rows if r["strategy"] == "routed" and r["kind"] == "shipped"]:
        p = paper.get(r["scenario"])
        speedup = p["sim_time_s"] / r["sim_time_s"] if p and p["reached_goal"] and r["sim_time_s"] > 0 else float("nan")
        good = (r["reached_goal"] and r["contacts"] == 0 and r["max_distortion"] <= 0.05 and speedup >= 1.5)
        print("%s  routed on %-40s goal %s, contacts %d, max distortion %.4f, %.2fx faster than paper" % (
            "PASS" if good else "FAIL", r["scenario"], "yes" if r["reached_goal"] else "no", r["contacts"],
            r["max_distortion"], speedup))
        ok &= good
    return ok


def plot(rows, path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("note: no matplotlib, no plot")
        return
    strategies = sorted({r["strategy"] for r in rows})
    kinds = ["shipped", "hard"]
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    width = 0.8 / max(1, len(strategies))
    for k, s in enumerate(strategies):
        rate, tpm, dist = [], [], []
        for kind in kinds:
            g = [r for r in rows if r["strategy"] == s and r["kind"] == kind]
            okr = [r for r in g if r["reached_goal"]]
            rate.append(100.0 * len(okr) / len(g) if g else 0)
            tpm.append(mean([r["time_per_m"] for r in okr]) if okr else 0)
            dist.append(max([r["max_distortion"] for r in g]) if g else 0)
        xs = [i + k * width for i in range(len(kinds))]
        axes[0].bar(xs, rate, width, label=s)
        axes[1].bar(xs, tpm, width, label=s)
        axes[2].bar(xs, dist, width, label=s)
    for ax, title in zip(axes, ["goal reached, %", "time to goal per metre of path, s/m", "max distortion"]):
        ax.set_xticks([i + 0.4 - width / 2 for i in range(len(kinds))])
        ax.set_xticklabels(["shipped scenarios", "hard maps"])
        ax.set_title(title)
        ax.legend()
    axes[2].axhline(0.05, color="k", lw=0.8, ls="--")
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def main():
    out = sys.argv[1]
    rows = load(out)
    if not rows:
        print("error: no run summaries under %s/runs" % out, file=sys.stderr)
        return 3
    with open(os.path.join(out, "strategies.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS)
        w.writeheader()
        w.writerows(rows)
    table(rows)
    print()
    ok = targets(rows)
    plot(rows, os.path.join(out, "strategies.png"))
    print("\nwrote %s/strategies.csv and %s/strategies.png" % (out, out))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
