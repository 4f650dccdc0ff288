#!/usr/bin/python3
"""Summarise and plot a herd sweep (`herd sweep SPEC --out DIR`).

Usage:
    /usr/bin/python3 scripts/plot_sweep.py DIR
    /usr/bin/python3 scripts/plot_sweep.py DIR --x delay_ms --y time_to_goal [--hue strategy]
                                           [--style bars|band] [--out FILE.png]

Reads DIR/results.csv (one row per run: its axes -- scenario, loss, qos, seed, delay_ms,
jitter_ms, loss_model, clock, mode, strategy, max_time and any scenario key path the sweep
varied -- the run's exit status and its summary figures flattened with dots) and every
run's DIR/runs/<run>/latency.csv.  Without --x it writes:

  DIR/table.md                per cell (one value of every axis but the seed): runs,
                              success rate with its 95 % Wilson interval, and each figure
                              as median [q1, q3] (5 runs or more) or median [min, max]
  DIR/success_vs_loss.png     share of runs that reached the goal, Wilson error bars
  DIR/time_vs_loss.png        simulated time to the goal (successful runs), spread as above
  DIR/distortion_vs_loss.png  max formation distortion
  DIR/rtt_cdf.png             CDF of the command round trip, per loss level, per QoS set
  DIR/<same>_vs_<axis>.png    the three figures above against every other numeric axis
                              the sweep varied (delay_ms, jitter_ms, max_time, ...)

With --x AXIS --y METRIC [--where AXIS=VALUE ...] it draws that one plot (default DIR/<METRIC>_vs_<AXIS>.png): any axis
against any metric -- time_to_goal (successful runs), success_rate, or any numeric column of
results.csv (max_distortion, commands_missed, rtt_us.p99 ...) -- one line per value of --hue
(and of every other axis the sweep varied, so that no two cells are pooled), one panel per
scenario.  Error bars by default, bands with --style band.

A missing column or an empty cell (a figure that a run did not report) is skipped, never
fatal.  Runs that failed (exit status 2 or 3) count in the table's run count but not in the
figures or the success rate.  Needs only the standard library, matplotlib (Agg backend) and
sweep_stats.py beside this script.  A missing or malformed results.csv, or an unknown axis or
metric, ends the script with exit status 2 and one message.
"""

import argparse
import csv
import io
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sweep_stats as st  # noqa: E402

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PROG = "plot_sweep.py"
QOS_STYLE = {
    "reliable": dict(color="#1f5fbf", marker="o", linestyle="-"),
    "best_effort": dict(color="#d9730d", marker="s", linestyle="--"),
}
OTHER_STYLE = dict(color="#555555", marker="^", linestyle=":")
MAX_CDF_POINTS = 2000
# The axes of a run, in results.csv's order; the scenario key paths a sweep varied sit between
# max_time and run_kind.
BASE_AXES = ["scenario", "loss", "qos", "delay_ms", "jitter_ms", "loss_model", "clock",
             "mode", "strategy", "max_time"]
METRIC_ALIASES = {"distortion": "max_distortion", "time": "time_to_goal",
                  "success": "success_rate"}


class InputError(Exception):
    pass


# --------------------------------------------------------------------------
# input


def num(row, key):
    """The cell as a finite float, or None when missing or empty."""
    v = row.get(key)
    if v is None:
        return None
    v = v.strip()
    if not v:
        return None
    try:
        x = float(v)
    except ValueError:
        return None
    return x if math.isfinite(x) else None


def load_results(path):
    if not os.path.isfile(path):
        raise InputError("missing input file: %s" % path)
    try:
        with open(path, newline="", encoding="utf-8") as f:
            reader = csv.DictReader(f)
            if reader.fieldnames is None:
                raise InputError("malformed %s: file is empty" % path)
            for key in ("scenario", "loss", "qos"):
                if key not in reader.fieldnames:
                    raise InputError("malformed %s: header lacks column \"%s\""
                                     % (path, key))
            rows = []
            for row in reader:
                if not any((v or "").strip() for v in row.values()
                           if isinstance(v, str)):
                    continue
                loss = num(row, "loss")
                if loss is None:
                    raise InputError("malformed %s: line %d: loss is not a "
                                     "number" % (path, reader.line_num))
                row["_loss"] = loss
                rows.append(row)
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise InputError("cannot read %s: %s" % (path, e))
    return rows


def ended(row):
    """The run ended as an experiment (goal reached or not): status 0 or 1."""
    code = num(row, "exit_code")
    return code in (0.0, 1.0)


def succeeded(row):
    return ended(row) and num(row, "reached_goal") == 1.0


def fmt_loss(x):
    return ("%g" % x)


def ordered(values, preferred=()):
    out = [v for v in preferred if v in values]
    out += sorted(v for v in values if v not in out)
    return out


def median(values):
    values = [v for v in values if v is not None]
    return statistics.median(values) if values else None


def read_latency(run_dir):
    """rtt_us of the rows with status ok or late, or [] when there is none."""
    path = os.path.join(run_dir, "latency.csv")
    out = []
    if not os.path.isfile(path):
        return out
    try:
        with open(path, newline="", encoding="utf-8") as f:
            text = f.read()
        if text and not text.endswith("\n"):
            # herd ends every line it writes: this one was cut by a killed world.
            print("%s: warning: %s: line %d has no line end (the world was killed "
                  "while writing it): skipped" % (PROG, path, text.count("\n") + 1),
                  file=sys.stderr)
            text = text[:text.rfind("\n") + 1]
        reader = csv.DictReader(io.StringIO(text))
        if not reader.fieldnames or "rtt_us" not in reader.fieldnames:
            return out
        has_status = "status" in reader.fieldnames
        for row in reader:
            if has_status and (row.get("status") or "").strip() not in (
                    "ok", "late"):
                continue
            v = num(row, "rtt_us")
            if v is not None and v >= 0:
                out.append(v)
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        print("%s: warning: cannot read %s: %s" % (PROG, path, e),
              file=sys.stderr)
        return []
    return out


# --------------------------------------------------------------------------
# axes and cells


def axis_columns(fieldnames):
    """The axes results.csv holds (without seed), in its order."""
    cols = [c for c in BASE_AXES if c in fieldnames]
    if "max_time" in fieldnames and "run_kind" in fieldnames:
        a, b = fieldnames.index("max_time"), fieldnames.index("run_kind")
        cols += [c for c in fieldnames[a + 1:b] if c not in cols]
    return cols


def is_numeric_axis(rows, axis):
    vals = [(r.get(axis) or "").strip() for r in rows]
    return bool(vals) and all(num(r, axis) is not None for r in rows)


def axis_values(rows, axis):
    """The distinct values of an axis: numbers sorted, names in first-seen order (QoS sets
    reliable first)."""
    if is_numeric_axis(rows, axis):
        return sorted(set(num(r, axis) for r in rows))
    seen = []
    for r in rows:
        v = (r.get(axis) or "").strip()
        if v not in seen:
            seen.append(v)
    return ordered(seen, ("reliable", "best_effort")) if axis == "qos" else seen


def value_of(row, axis, numeric):
    return num(row, axis) if numeric else (row.get(axis) or "").strip()


def varying(rows, axes):
    return [a for a in axes if len(axis_values(rows, a)) > 1]


def fmt_value(v):
    return ("%g" % v) if isinstance(v, float) else str(v)


# --------------------------------------------------------------------------
# metrics: each gives, for the runs of one cell, (centre, low, high) or None


def metric_of(name):
    name = METRIC_ALIASES.get(name, name)
    if name == "success_rate":
        def success(runs):
            ok = [r for r in runs if ended(r)]
            wins = sum(1 for r in ok if succeeded(r))
            w = st.wilson(wins, len(ok))
            return None if w is None else (100.0 * wins / len(ok), 100 * w[0], 100 * w[1])
        return success
    column = "sim_time_s" if name == "time_to_goal" else name
    among = succeeded if name == "time_to_goal" else ended

    def spread(runs):
        s = st.spread([num(r, column) for r in runs if among(r)])
        return None if s is None else s[:3]
    return spread


METRIC_LABELS = {
    "success_rate": "runs that reached the goal [%] (95 % Wilson interval)",
    "time_to_goal": "simulated time to goal [s] (successful runs)",
    "max_distortion": "max edge distortion |d - d*| / d*",
}


# --------------------------------------------------------------------------
# the table


def cell_row(runs):
    ok = [r for r in runs if ended(r)]
    wins = [r for r in ok if succeeded(r)]

    def spr(key, among=ok, spec="%.1f"):
        return st.fmt_spread(st.spread([num(r, key) for r in among]), spec)

    def med(key, spec):
        m = median([num(r, key) for r in ok])
        return "-" if m is None else spec % m

    wall = [num(r, "wall_time_s") if num(r, "wall_time_s") is not None
            else num(r, "run_wall_s") for r in ok]
    wall_m = median(wall)
    return [str(len(runs)), str(len(runs) - len(ok)), st.fmt_rate(len(wins), len(ok)),
            spr("sim_time_s", wins), spr("max_distortion", ok, "%.4f"),
            med("rtt_us.p50", "%.0f"), med("rtt_us.p99", "%.0f"),
            med("links.command.loss_ratio", "%.3f"), spr("commands_missed", ok, "%g"),
            med("commands_late", "%g"), "-" if wall_m is None else "%.2f" % wall_m]


def write_table(path, rows, axes):
    # scenario, loss and qos always; every other axis where the sweep varies it
    shown = [a for a in axes if a in ("scenario", "loss", "qos")] + \
        [a for a in varying(rows, axes) if a not in ("scenario", "loss", "qos")]
    lines = [
        "# Sweep results",
        "",
        "One row per cell (a value of every axis; its runs are the seeds). Success rate: the "
        "share of the runs that ended as an experiment (exit status 0 or 1) that reached the "
        "goal, with its 95 %% Wilson interval in per cent. Figures: median [q1, q3] over the "
        "cell's runs when it has %d or more, median [min, max] below; time to goal over the "
        "runs that reached it; round trips, command loss, late commands and wall time are "
        "medians. `-`: no run reported the figure." % st.MIN_FOR_IQR,
        "",
        "| " + " | ".join(shown) + " | runs | failed | success rate [95 % CI] | "
        "time to goal [s] | max distortion | rtt p50 [us] | rtt p99 [us] | "
        "command loss (measured) | commands missed | commands late | wall time [s] |",
        "|" + "---|" * len(shown) + "---:|" * 11,
    ]
    numeric = {a: is_numeric_axis(rows, a) for a in shown}
    cells = {}
    for r in rows:
        cells.setdefault(tuple(value_of(r, a, numeric[a]) for a in shown), []).append(r)
    keys = sorted(cells, key=lambda k: [axis_values(rows, a).index(v) for a, v in zip(shown, k)])
    for k in keys:
        lines.append("| " + " | ".join(fmt_value(v) for v in k) + " | " +
                     " | ".join(cell_row(cells[k])) + " |")
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")


# --------------------------------------------------------------------------
# the plots


def panels(n):
    cols = min(n, 3)
    rows = int(math.ceil(n / float(cols)))
    fig, axes = plt.subplots(rows, cols, figsize=(5.2 * cols, 4.0 * rows),
                             dpi=110, squeeze=False)
    flat = [ax for line in axes for ax in line]
    for ax in flat[n:]:
        ax.set_visible(False)
    return fig, flat[:n]


def style_for(label, k):
    base = label.split(", ")[0]
    if base in QOS_STYLE and k < 2:
        return dict(QOS_STYLE[base])
    cmap = plt.get_cmap("tab10")
    markers = "o^sDv<>p*h"
    return dict(color=cmap(k % 10), marker=markers[k % len(markers)], linestyle="-")


def hue_label(row, hue_axes, numeric):
    return ", ".join("%s %s" % (a, fmt_value(value_of(row, a, numeric[a])))
                     if a != "qos" else fmt_value(value_of(row, a, numeric[a]))
                     for a in hue_axes) or "all runs"


def axis_plot(path, rows, axes, x, y, hue=None, style="bars", title=None):
    """y against x, one panel per scenario, one line per value of the hue axes (hue, then every
    other axis the sweep varies), so that no two cells are pooled."""
    metric = metric_of(y)
    y = METRIC_ALIASES.get(y, y)
    scenarios = axis_values(rows, "scenario") or ["(no runs)"]
    hue_axes = ([hue] if hue else []) + [a for a in varying(rows, axes)
                                         if a not in (x, hue, "scenario")]
    numeric = {a: is_numeric_axis(rows, a) for a in set(hue_axes) | {x}}
    xs_all = axis_values(rows, x)
    fig, panel_axes = panels(len(scenarios))
    for ax, sc in zip(panel_axes, scenarios):
        lines = {}
        for r in rows:
            if r.get("scenario") == sc:
                lines.setdefault(hue_label(r, hue_axes, numeric), []).append(r)
        labels = sorted(lines, key=lambda l: min(rows.index(r) for r in lines[l]))
        for k, label in enumerate(labels):
            pts = []
            for xv in xs_all:
                runs = [r for r in lines[label] if value_of(r, x, numeric[x]) == xv]
                m = metric(runs) if runs else None
                if m is not None:
                    pts.append((xv if numeric[x] else xs_all.index(xv), m))
            if not pts:
                continue
            px = [p[0] for p in pts]
            mid = [p[1][0] for p in pts]
            lo = [p[1][1] for p in pts]
            hi = [p[1][2] for p in pts]
            kw = style_for(label, k)
            if not numeric[x]:
                kw["linestyle"] = "none"  # names on the x axis: no line between them
            if style == "band":
                ax.plot(px, mid, label=label, linewidth=1.4, markersize=4, **kw)
                ax.fill_between(px, lo, hi, color=kw["color"], alpha=0.18, linewidth=0)
            else:
                # max(0, ...): a Wilson bound at 100 % lies a rounding error below it
                ax.errorbar(px, mid, yerr=[[max(0.0, m - l) for m, l in zip(mid, lo)],
                                           [max(0.0, h - m) for m, h in zip(mid, hi)]],
                            label=label, linewidth=1.4, markersize=4, capsize=3, **kw)
        ax.set_title(sc, fontsize=10)
        ax.set_xlabel(x)
        if not numeric[x]:
            ax.set_xticks(range(len(xs_all)))
            ax.set_xticklabels([fmt_value(v) for v in xs_all])
        ax.set_ylabel(METRIC_LABELS.get(y, y))
        if y == "success_rate":
            ax.set_ylim(-5, 105)
        ax.grid(True, linewidth=0.4, alpha=0.6)
        if ax.lines or ax.collections:
            ax.legend(fontsize=7)
        else:
            ax.text(0.5, 0.5, "no data", ha="center", va="center",
                    transform=ax.transAxes, color="#777777")
    fig.suptitle(title or "%s against %s\n(median and %s)" % (
        y, x, "95 % Wilson interval" if y == "success_rate"
        else "IQR, or min-max below %d runs" % st.MIN_FOR_IQR), fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)

def rtt_cdf(path, out_dir, rows, losses, qoses):
    fig, axes = panels(max(1, len(qoses)))
    cmap = plt.get_cmap("viridis")
    any_curve = False
    for ax, q in zip(axes, qoses or ["(none)"]):
        drawn = False
        for k, loss in enumerate(losses):
            samples = []
            for r in rows:
                if r["qos"] != q or r["_loss"] != loss:
                    continue
                rel = (r.get("run_dir") or "").strip()
                if not rel:
                    rel = os.path.join("runs", "%s-loss%s-%s-s%s" % (
                        r["scenario"], fmt_loss(loss), q,
                        (r.get("seed") or "").strip()))
                samples += read_latency(os.path.join(out_dir, rel))
            if not samples:
                continue
            samples.sort()
            n = len(samples)
            step = max(1, n // MAX_CDF_POINTS)
            idx = list(range(0, n, step))
            if idx[-1] != n - 1:
                idx.append(n - 1)
            xs = [samples[i] for i in idx]
            ys = [(i + 1) / float(n) for i in idx]
            colour = cmap(k / max(1.0, float(len(losses) - 1)) * 0.9)
            ax.step(xs, ys, where="post", color=colour, linewidth=1.3,
                    label="loss %s (%d samples)" % (fmt_loss(loss), n))
            drawn = any_curve = True
        ax.set_title("QoS %s" % q, fontsize=10)
        ax.set_xlabel("command round trip [us] (log scale)")
        ax.set_ylabel("fraction of commands (CDF)")
        ax.set_ylim(0.0, 1.0)
        ax.grid(True, which="both", linewidth=0.4, alpha=0.6)
        if drawn:
            ax.set_xscale("log")
            ax.legend(fontsize=8, loc="lower right")
        else:
            ax.text(0.5, 0.5, "no latency.csv samples", ha="center",
                    va="center", transform=ax.transAxes, color="#777777")
    fig.suptitle("Command round trip, world -> agent -> world "
                 "(rows with status ok or late)", fontsize=12)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return any_curve


# --------------------------------------------------------------------------


def parse_args(argv):
    ap = argparse.ArgumentParser(prog=PROG,
                                 description="Summarise and plot a herd sweep.")
    ap.add_argument("dir", metavar="DIR", help="the sweep directory "
                    "(holding results.csv and runs/)")
    ap.add_argument("--x", help="the axis on the x axis (loss, delay_ms, strategy, "
                    "sheepdog.speed ...): draw only this plot")
    ap.add_argument("--y", default="time_to_goal", help="the metric: time_to_goal, "
                    "success_rate, or a numeric column of results.csv (default time_to_goal)")
    ap.add_argument("--hue", help="one line per value of this axis")
    ap.add_argument("--style", choices=("bars", "band"), default="bars",
                    help="spread as error bars (default) or bands")
    ap.add_argument("--where", action="append", default=[], metavar="AXIS=VALUE",
                    help="only the runs with this value of this axis (repeatable)")
    ap.add_argument("--out", help="the PNG file (default DIR/<y>_vs_<x>.png)")
    return ap.parse_args(argv)


def select(rows, axes, wheres):
    """The rows matching every AXIS=VALUE (numbers compared as numbers)."""
    for w in wheres:
        axis, sep, value = w.partition("=")
        if not sep or axis not in axes:
            raise InputError("--where: expected AXIS=VALUE with one of this sweep's axes (%s), got '%s'"
                             % (", ".join(axes), w))
        try:
            x = float(value)
            rows = [r for r in rows if num(r, axis) == x or (r.get(axis) or "").strip() == value]
        except ValueError:
            rows = [r for r in rows if (r.get(axis) or "").strip() == value]
        if not rows:
            raise InputError("--where %s: no run has this value" % w)
    return rows


def check_choice(rows, fieldnames, axes, args):
    if args.x not in axes:
        raise InputError("--x: unknown axis '%s' (this sweep's axes: %s)" % (args.x, ", ".join(axes)))
    if args.hue and args.hue not in axes:
        raise InputError("--hue: unknown axis '%s' (this sweep's axes: %s)" % (args.hue, ", ".join(axes)))
    y = METRIC_ALIASES.get(args.y, args.y)
    if y not in ("time_to_goal", "success_rate") and y not in fieldnames:
        raise InputError("--y: unknown metric '%s' (time_to_goal, success_rate, or a column of "
                         "results.csv)" % args.y)


def draw_all(out, rows, axes):
    written = [os.path.join(out, "table.md")]
    write_table(written[0], rows, axes)
    numeric_axes = ["loss"] + [a for a in varying(rows, axes)
                               if a != "loss" and is_numeric_axis(rows, a)]
    for x in numeric_axes:
        for name, y in (("success", "success_rate"), ("time", "time_to_goal"),
                        ("distortion", "max_distortion")):
            p = os.path.join(out, "%s_vs_%s.png" % (name, x))
            axis_plot(p, rows, axes, x, y, hue="qos" if "qos" in axes else None)
            written.append(p)
    losses = sorted(set(r["_loss"] for r in rows))
    qoses = axis_values(rows, "qos") if rows else []
    p = os.path.join(out, "rtt_cdf.png")
    rtt_cdf(p, out, rows, losses, qoses)
    written.append(p)
    return written


def main(argv=None):
    args = parse_args(argv)
    out = args.dir
    try:
        if not os.path.isdir(out):
            raise InputError("missing sweep directory: %s" % out)
        path = os.path.join(out, "results.csv")
        rows = load_results(path)
        with open(path, newline="", encoding="utf-8") as f:
            fieldnames = next(csv.reader(f))
        axes = axis_columns(fieldnames)
        if args.x:
            check_choice(rows, fieldnames, axes, args)
            rows = select(rows, axes, args.where)
    except InputError as e:
        print("%s: %s" % (PROG, e), file=sys.stderr)
        return 2
    if not rows:
        print("%s: warning: %s has no runs; the plots are empty"
              % (PROG, os.path.join(out, "results.csv")), file=sys.stderr)
    if args.x:
        y = METRIC_ALIASES.get(args.y, args.y)
        p = args.out or os.path.join(out, "%s_vs_%s.png" % (y, args.x))
        axis_plot(p, rows, axes, args.x, args.y, hue=args.hue, style=args.style)
        written = [p]
    else:
        written = draw_all(out, rows, axes)
    for w in written:
        print(w)
    return 0


if __name__ == "__main__":
    sys.exit(main())
