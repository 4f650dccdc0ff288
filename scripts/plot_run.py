#!/usr/bin/python3
"""Plot one herd run as an XY picture in the style of the paper's Figures 5-6,
and as a timeline.

Usage:
    /usr/bin/python3 scripts/plot_run.py RUN_DIR [--out FILE] [--timeline FILE]

Reads RUN_DIR/plan.json, RUN_DIR/trajectory.csv and (optionally)
RUN_DIR/summary.json and writes RUN_DIR/trajectory.png (or FILE) and
RUN_DIR/timeline.png (or the --timeline FILE).

Drawn: the arena (axes limits), the eps margins (grey: every obstacle grown by
eps on every side with square corners, plus a band of width eps along the
inside of the arena edge), the obstacles (black), the A* path (dashed), the
waypoints (hollow squares), the c_F track (black), the sheepdog track (blue),
the formation and the sheepdog at 5 instants evenly spaced in time, and the
start and goal.  Formation edges come from plan.json "edges" (pairs of sheep
ids as numbered in the CSV columns s<id>_x; 0-based ids are accepted too) or,
without that key, the polygon joining the sheep in id order.

The timeline shows, against simulated time, the distance of c_F to the goal
and the largest edge distortion |d - d*| / d* (d* taken from the first row of
trajectory.csv), with the fault windows of summary.json "fault_windows"
({kind: crash|partition, process or processes, from, to}) shaded, one colour
per kind and labelled with the process, as Jepsen's plots shade nemesis
activity.  A run without fault windows gets no shading.
A run with RUN_DIR/ages.csv (links in simulated time) gets a third panel: per
tick, the largest age over the agents of the observation acted on and of the
command applied, in simulated ms.

Needs only the standard library, numpy and matplotlib (Agg backend).  Any
missing or malformed input ends the script with exit status 2 and a single
message naming the file, except a last line of trajectory.csv without its line
end (a world killed while writing it): that line is skipped with a warning.
"""

import argparse
import csv
import io
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch, Rectangle  # noqa: E402
import numpy as np  # noqa: E402

PROG = "plot_run.py"
N_SNAPSHOTS = 5
MAX_TRACK_POINTS = 4000

MARGIN_GREY = "#d0d0d0"
PATH_COLOUR = "#555555"
DOG_COLOUR = "#1f5fbf"
SHEEP_COLOUR = "#d9730d"
EDGE_COLOUR = "#8a4a08"


class InputError(Exception):
    """A missing or malformed input file; the message names the file."""


# --------------------------------------------------------------------------
# input


def _load_json(path, required):
    if not os.path.isfile(path):
        if required:
            raise InputError("missing input file: %s" % path)
        return None
    try:
        with open(path, "r", encoding="utf-8") as f:
            data = json.load(f)
    except (OSError, UnicodeDecodeError) as e:
        raise InputError("cannot read %s: %s" % (path, e))
    except json.JSONDecodeError as e:
        raise InputError("malformed %s: invalid JSON (%s)" % (path, e))
    if not isinstance(data, dict):
        raise InputError("malformed %s: top level is not a JSON object" % path)
    return data


def _is_num(v):
    return (isinstance(v, (int, float)) and not isinstance(v, bool)
            and math.isfinite(v))


def _num_list(path, key, value, n):
    if (not isinstance(value, list) or len(value) != n
            or not all(_is_num(v) for v in value)):
        raise InputError("malformed %s: %s must be a list of %d numbers, got %s"
                         % (path, key, n, json.dumps(value)[:80]))
    return [float(v) for v in value]


def _list_of(path, key, value, n):
    if not isinstance(value, list):
        raise InputError("malformed %s: %s must be a list" % (path, key))
    return [_num_list(path, "%s[%d]" % (key, i), v, n)
            for i, v in enumerate(value)]


def load_plan(path):
    plan = _load_json(path, required=True)
    for key in ("arena", "eps", "start", "goal", "obstacles", "path",
                "waypoints"):
        if key not in plan:
            raise InputError("malformed %s: missing key \"%s\"" % (path, key))
    out = {
        "arena": _num_list(path, "arena", plan["arena"], 4),
        "start": _num_list(path, "start", plan["start"], 2),
        "goal": _num_list(path, "goal", plan["goal"], 2),
        "obstacles": _list_of(path, "obstacles", plan["obstacles"], 4),
        "path": _list_of(path, "path", plan["path"], 2),
        "waypoints": _list_of(path, "waypoints", plan["waypoints"], 2),
        "scenario": plan.get("scenario"),
        "edges": plan.get("edges"),
    }
    if not _is_num(plan["eps"]) or plan["eps"] < 0:
        raise InputError("malformed %s: eps must be a number >= 0" % path)
    out["eps"] = float(plan["eps"])
    if out["arena"][2] <= 0 or out["arena"][3] <= 0:
        raise InputError("malformed %s: arena size must be positive" % path)
    for i, o in enumerate(out["obstacles"]):
        if o[2] < 0 or o[3] < 0:
            raise InputError("malformed %s: obstacles[%d] has a negative size"
                             % (path, i))
    if out["edges"] is not None and not isinstance(out["edges"], list):
        raise InputError("malformed %s: edges must be a list of [i, j]" % path)
    return out


_SHEEP_COL = re.compile(r"^s(\d+)_([xy])$")


def without_torn_last_line(path, text):
    """The text without a last line that lacks its line end: herd ends every line it
    writes, so such a line is what a world killed while writing leaves. Skipped with a
    warning, so that a failed run is still drawn from what was written."""
    if text and not text.endswith("\n"):
        lines = text.count("\n") + 1
        print("%s: warning: %s: line %d has no line end (the world was killed while "
              "writing it): skipped" % (PROG, path, lines), file=sys.stderr)
        return text[:text.rfind("\n") + 1]
    return text


def load_trajectory(path):
    """Return dict: t, cf (N,2), dog (N,2), sheep (N,K,2), sheep_ids [K]."""
    if not os.path.isfile(path):
        raise InputError("missing input file: %s" % path)
    try:
        with open(path, "r", newline="", encoding="utf-8") as f:
            reader = csv.reader(io.StringIO(without_torn_last_line(path, f.read())))
            try:
                header = next(reader)
            except StopIteration:
                raise InputError("malformed %s: file is empty" % path)
            header = [h.strip() for h in header]
            col = {name: i for i, name in enumerate(header)}
            for name in ("t", "cf_x", "cf_y", "dog_x", "dog_y"):
                if name not in col:
                    raise InputError("malformed %s: header lacks column \"%s\""
                                     % (path, name))
            sheep = {}
            for i, name in enumerate(header):
                m = _SHEEP_COL.match(name)
                if m:
                    sheep.setdefault(int(m.group(1)), {})[m.group(2)] = i
            for sid, xy in sheep.items():
                if set(xy) != {"x", "y"}:
                    raise InputError("malformed %s: sheep %d lacks its x or y "
                                     "column" % (path, sid))
            ids = sorted(sheep)
            numeric = [col["t"], col["cf_x"], col["cf_y"], col["dog_x"],
                       col["dog_y"]]
            for sid in ids:
                numeric += [sheep[sid]["x"], sheep[sid]["y"]]
            ncols = len(header)
            rows = []
            for row in reader:
                if not row or (len(row) == 1 and not row[0].strip()):
                    continue
                line = reader.line_num
                if len(row) != ncols:
                    raise InputError("malformed %s: line %d has %d fields, "
                                     "header has %d"
                                     % (path, line, len(row), ncols))
                try:
                    vals = [float(row[i]) for i in numeric]
                except ValueError:
                    raise InputError("malformed %s: non-numeric value on "
                                     "line %d" % (path, line))
                if not all(math.isfinite(v) for v in vals):
                    raise InputError("malformed %s: non-finite value on "
                                     "line %d" % (path, line))
                rows.append(vals)
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise InputError("cannot read %s: %s" % (path, e))
    if not rows:
        raise InputError("malformed %s: no data rows" % path)
    a = np.asarray(rows, dtype=float)
    k = len(ids)
    return {
        "t": a[:, 0],
        "cf": a[:, 1:3],
        "dog": a[:, 3:5],
        "sheep": a[:, 5:5 + 2 * k].reshape(len(a), k, 2),
        "sheep_ids": ids,
    }


def formation_edges(plan_path, edges, sheep_ids):
    """Edges as pairs of column indices into the sheep array."""
    k = len(sheep_ids)
    if edges is None:
        if k < 2:
            return []
        if k == 2:
            return [(0, 1)]
        return [(i, (i + 1) % k) for i in range(k)]
    pairs = []
    for e in edges:
        if (not isinstance(e, list) or len(e) != 2
                or not all(isinstance(v, int) and not isinstance(v, bool)
                           for v in e)):
            raise InputError("malformed %s: edges must be a list of [i, j] "
                             "integer sheep ids" % plan_path)
        pairs.append((e[0], e[1]))
    pos = {sid: n for n, sid in enumerate(sheep_ids)}
    flat = [v for p in pairs for v in p]
    # Ids normally match the CSV numbering (s1, s2, ...); accept 0-based ids
    # when they are clearly 0-based (a 0 appears and the CSV has no s0).
    if flat and 0 in flat and 0 not in pos:
        pos = {n: n for n in range(k)}
    for i, j in pairs:
        if i not in pos or j not in pos:
            raise InputError("malformed %s: edge [%d, %d] names a sheep that "
                             "is not in trajectory.csv" % (plan_path, i, j))
    return [(pos[i], pos[j]) for i, j in pairs]


# --------------------------------------------------------------------------
# drawing


def _subsample(xy):
    n = len(xy)
    if n <= MAX_TRACK_POINTS:
        return xy
    idx = np.unique(np.r_[np.linspace(0, n - 1, MAX_TRACK_POINTS).astype(int),
                          n - 1])
    return xy[idx]


def snapshot_indices(t):
    if len(t) == 1:
        return [0]
    targets = np.linspace(t[0], t[-1], N_SNAPSHOTS)
    idx = [int(np.argmin(np.abs(t - x))) for x in targets]
    idx[0], idx[-1] = 0, len(t) - 1
    out = []
    for i in idx:
        if i not in out:
            out.append(i)
    return out


def make_title(scenario, summary):
    if not summary:
        return "%s" % scenario
    parts = []
    reached = summary.get("reached_goal")
    sim_t = summary.get("sim_time_s")
    if reached is True:
        if _is_num(sim_t):
            parts.append("reached goal in %.1f s" % sim_t)
        else:
            parts.append("reached goal")
    elif reached is False:
        parts.append("did not reach the goal")
    if summary.get("failure"):
        parts.append("failed: %s" % summary["failure"])
    md = summary.get("max_distortion")
    if _is_num(md):
        parts.append("max distortion %.3f" % md)
    return "%s: %s" % (scenario, ", ".join(parts)) if parts else scenario


def _draw_margins_and_obstacles(ax, plan):
    ax_x, ax_y, ax_l, ax_w = plan["arena"]
    eps = plan["eps"]
    # eps margins: arena band (clipped to the arena by the axes) + grown
    # obstacles, all opaque so overlaps do not darken.
    grey = dict(facecolor=MARGIN_GREY, edgecolor="none", zorder=1)
    if eps > 0:
        b = min(eps, ax_l / 2.0, ax_w / 2.0)
        for r in ((ax_x, ax_y, ax_l, b), (ax_x, ax_y + ax_w - b, ax_l, b),
                  (ax_x, ax_y, b, ax_w), (ax_x + ax_l - b, ax_y, b, ax_w)):
            ax.add_patch(Rectangle((r[0], r[1]), r[2], r[3], **grey))
        for ox, oy, ol, ow in plan["obstacles"]:
            ax.add_patch(Rectangle((ox - eps, oy - eps), ol + 2 * eps,
                                   ow + 2 * eps, **grey))
    for ox, oy, ol, ow in plan["obstacles"]:
        ax.add_patch(Rectangle((ox, oy), ol, ow, facecolor="black",
                               edgecolor="none", zorder=2))


def _draw_plan(ax, plan):
    """The A* path and the waypoints."""
    if plan["path"]:
        p = np.asarray(plan["path"])
        ax.plot(p[:, 0], p[:, 1], linestyle=(0, (4, 3)), linewidth=1.0,
                color=PATH_COLOUR, zorder=3)
    if plan["waypoints"]:
        w = np.asarray(plan["waypoints"])
        ax.plot(w[:, 0], w[:, 1], linestyle="none", marker="s", markersize=7,
                markerfacecolor="none", markeredgecolor="black",
                markeredgewidth=1.0, zorder=6)


def _draw_tracks(ax, traj):
    """The sheepdog's and c_F's tracks."""
    dog = _subsample(traj["dog"])
    ax.plot(dog[:, 0], dog[:, 1], color=DOG_COLOUR, linewidth=0.7,
            alpha=0.85, zorder=4)
    cf = _subsample(traj["cf"])
    ax.plot(cf[:, 0], cf[:, 1], color="black", linewidth=1.4, zorder=5)


def _draw_snapshots(ax, traj, edges):
    """The formation and the sheepdog at a few instants."""
    sheep = traj["sheep"]
    span = float(traj["t"][-1] - traj["t"][0])
    tfmt = "t=%.0f s" if span >= 10 else ("t=%.1f s" if span >= 1
                                          else "t=%.2f s")
    for i in snapshot_indices(traj["t"]):
        pts = sheep[i]
        for a, b in edges:
            ax.plot([pts[a, 0], pts[b, 0]], [pts[a, 1], pts[b, 1]],
                    color=EDGE_COLOUR, linewidth=0.8, zorder=7)
        if len(pts):
            ax.plot(pts[:, 0], pts[:, 1], linestyle="none", marker="o",
                    markersize=4.5, color=SHEEP_COLOUR,
                    markeredgecolor=EDGE_COLOUR, markeredgewidth=0.5,
                    zorder=8)
            ax.annotate(tfmt % traj["t"][i],
                        xy=(pts[:, 0].mean(), pts[:, 1].max()),
                        xytext=(0, 5), textcoords="offset points",
                        ha="center", va="bottom", fontsize=7,
                        color=EDGE_COLOUR, zorder=10)
        ax.plot(traj["dog"][i, 0], traj["dog"][i, 1], linestyle="none",
                marker="D", markersize=4.5, color=DOG_COLOUR,
                markeredgecolor="white", markeredgewidth=0.4, zorder=8)


def _draw_start_and_goal(ax, plan):
    sx, sy = plan["start"]
    gx, gy = plan["goal"]
    ax.plot(sx, sy, linestyle="none", marker="^", markersize=10,
            color="#2ca02c", markeredgecolor="black", markeredgewidth=0.6,
            zorder=5.5)
    ax.plot(gx, gy, linestyle="none", marker="*", markersize=14,
            color="#d62728", markeredgecolor="black", markeredgewidth=0.6,
            zorder=5.5)


def _legend_handles(plan, traj):
    eps = plan["eps"]
    n_snap = len(snapshot_indices(traj["t"]))
    handles = []
    if plan["obstacles"]:
        handles.append(Patch(facecolor="black", label="obstacle"))
    if eps > 0:
        handles.append(Patch(facecolor=MARGIN_GREY,
                             label="eps margin (%.2g m)" % eps))
    if plan["path"]:
        handles.append(Line2D([], [], color=PATH_COLOUR,
                              linestyle=(0, (4, 3)), linewidth=1.0,
                              label="A* path"))
    if plan["waypoints"]:
        handles.append(Line2D([], [], linestyle="none", marker="s",
                              markersize=7, markerfacecolor="none",
                              markeredgecolor="black", label="waypoint"))
    handles += [
        Line2D([], [], color="black", linewidth=1.4, label="$c_F$ track"),
        Line2D([], [], color=DOG_COLOUR, linewidth=0.7,
               label="sheepdog track"),
    ]
    if traj["sheep_ids"]:
        handles.append(Line2D([], [], color=EDGE_COLOUR, linewidth=0.8,
                              marker="o", markersize=4.5,
                              markerfacecolor=SHEEP_COLOUR,
                              markeredgecolor=EDGE_COLOUR,
                              markeredgewidth=0.5,
                              label="formation (%d instant%s)"
                              % (n_snap, "" if n_snap == 1 else "s")))
    handles += [
        Line2D([], [], linestyle="none", marker="D", markersize=4.5,
               color=DOG_COLOUR, label="sheepdog"),
        Line2D([], [], linestyle="none", marker="^", markersize=9,
               color="#2ca02c", markeredgecolor="black",
               markeredgewidth=0.6, label="start"),
        Line2D([], [], linestyle="none", marker="*", markersize=12,
               color="#d62728", markeredgecolor="black",
               markeredgewidth=0.6, label="goal"),
    ]
    return handles


def plot(plan, traj, summary, edges, out_path):
    ax_x, ax_y, ax_l, ax_w = plan["arena"]

    fig, ax = plt.subplots(figsize=(7, 7), dpi=120)
    ax.set_xlim(ax_x, ax_x + ax_l)
    ax.set_ylim(ax_y, ax_y + ax_w)
    ax.set_aspect("equal", adjustable="box")
    for s in ax.spines.values():
        s.set_linewidth(0.8)

    _draw_margins_and_obstacles(ax, plan)
    _draw_plan(ax, plan)
    _draw_tracks(ax, traj)
    _draw_snapshots(ax, traj, edges)
    _draw_start_and_goal(ax, plan)

    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    scenario = plan["scenario"] or (summary or {}).get("scenario") or "run"
    ax.set_title(make_title(scenario, summary), fontsize=11)

    ax.legend(handles=_legend_handles(plan, traj), loc="upper center",
              bbox_to_anchor=(0.5, -0.09), ncol=4, fontsize=8,
              frameon=False, handlelength=2.2, columnspacing=1.2)

    fig.tight_layout()
    out_dir = os.path.dirname(os.path.abspath(out_path))
    os.makedirs(out_dir, exist_ok=True)
    fig.savefig(out_path, dpi=120)
    plt.close(fig)


# --------------------------------------------------------------------------
# timeline

WINDOW_COLOURS = {"crash": "#d62728", "partition": "#9467bd"}
OTHER_WINDOW_COLOUR = "#7f7f7f"


def edge_distortion(traj, edges):
    """Largest edge distortion per row; desired distances from row 0."""
    sheep = traj["sheep"]
    n = len(sheep)
    worst = np.zeros(n)
    for a, b in edges:
        d = np.linalg.norm(sheep[:, a, :] - sheep[:, b, :], axis=1)
        d0 = d[0]
        if not d0 > 1e-12:
            continue
        worst = np.maximum(worst, np.abs(d - d0) / d0)
    return worst


def fault_windows(summary, t_end):
    """[(kind, label, from, to)] from summary.json; malformed entries skipped."""
    raw = (summary or {}).get("fault_windows")
    if not isinstance(raw, list):
        return []
    out = []
    for w in raw:
        if not isinstance(w, dict):
            continue
        start = w.get("from")
        if not _is_num(start):
            continue
        end = w.get("to")
        end = float(end) if _is_num(end) else t_end  # no end: until the run's end
        if end <= start:
            continue
        kind = str(w.get("kind") or "fault")
        procs = w.get("processes", w.get("process"))
        if isinstance(procs, list):
            label = ", ".join(str(p) for p in procs)
        elif procs is None:
            label = ""
        else:
            label = str(procs)
        out.append((kind, label, float(start), end))
    return out


def load_ages(path, dt):
    """ages.csv (links in simulated time) as (t, observation max, command max) per tick, ms;
    None without the file. A torn last line is skipped with a warning; a bad row is an error."""
    if not os.path.exists(path):
        return None
    with open(path, encoding="utf-8") as f:
        text = without_torn_last_line(path, f.read())
    lines = text.splitlines()
    if not lines or lines[0] != "tick,agent,observation_age_ms,command_age_ms":
        raise InputError("%s: not an ages.csv (header %r)" % (path, lines[0] if lines else ""))
    obs, cmd = {}, {}
    for n, line in enumerate(lines[1:], start=2):
        parts = line.split(",")
        try:
            tick, o, c = int(parts[0]), float(parts[2]), float(parts[3])
        except (ValueError, IndexError):
            raise InputError("%s: line %d: expected tick,agent,ms,ms, got %r" % (path, n, line))
        obs[tick] = max(obs.get(tick, 0.0), o)
        cmd[tick] = max(cmd.get(tick, 0.0), c)
    ticks = sorted(obs)
    return (np.asarray(ticks, dtype=float) * dt, np.asarray([obs[k] for k in ticks]),
            np.asarray([cmd[k] for k in ticks]))


def plot_ages(ax, ages):
    t, obs, cmd = ages
    ax.step(t, obs, where="post", color="#1f77b4", linewidth=1.0)
    ax.step(t, cmd, where="post", color="#ff7f0e", linewidth=1.0)
    ax.set_ylabel("age, max over agents\n[ms, simulated]")
    ax.set_ylim(bottom=0)


def plot_timeline(plan, traj, summary, edges, out_path, ages=None):
    t = traj["t"]
    goal = np.asarray(plan["goal"], dtype=float)
    dist = np.linalg.norm(traj["cf"] - goal, axis=1)
    distortion = edge_distortion(traj, edges)
    t_end = float(t[-1]) if len(t) else 0.0
    windows = fault_windows(summary, t_end)

    if ages is not None and len(ages[0]):
        fig, (ax_d, ax_s, ax_a) = plt.subplots(3, 1, figsize=(9, 7.4), dpi=120, sharex=True)
        plot_ages(ax_a, ages)
        panels = (ax_d, ax_s, ax_a)
    else:
        fig, (ax_d, ax_s) = plt.subplots(2, 1, figsize=(9, 5.6), dpi=120, sharex=True)
        ax_a = None
        panels = (ax_d, ax_s)
    step = max(1, len(t) // MAX_TRACK_POINTS)
    idx = np.unique(np.r_[np.arange(0, len(t), step), len(t) - 1])
    ax_d.plot(t[idx], dist[idx], color="black", linewidth=1.2)
    ax_d.set_ylabel("$c_F$ distance to goal [m]")
    ax_d.set_ylim(bottom=0)
    # distortion: keep every row's peak, a subsampled line would hide spikes
    if step > 1:
        n = (len(t) // step) * step
        peaks = distortion[:n].reshape(-1, step).max(axis=1)
        tt = t[:n].reshape(-1, step)[:, 0]
        if n < len(t):
            peaks = np.r_[peaks, distortion[n:].max()]
            tt = np.r_[tt, t[n]]
        ax_s.plot(tt, peaks, color=EDGE_COLOUR, linewidth=1.0)
    else:
        ax_s.plot(t, distortion, color=EDGE_COLOUR, linewidth=1.0)
    ax_s.set_ylabel("max edge distortion\n|d - d*| / d*")
    (ax_a if ax_a is not None else ax_s).set_xlabel("simulated time [s]")
    ax_s.set_ylim(bottom=0)
    ax_s.set_xlim(float(t[0]) if len(t) else 0.0, max(t_end, 1e-9))

    kinds = []
    for kind, label, start, end in windows:
        colour = WINDOW_COLOURS.get(kind, OTHER_WINDOW_COLOUR)
        for ax in panels:
            ax.axvspan(start, min(end, t_end) if t_end > start else end,
                       facecolor=colour, alpha=0.18, edgecolor=colour,
                       linewidth=0.6, zorder=0)
        if label:
            ax_d.text(start, 0.98, " " + label, transform=ax_d.get_xaxis_transform(),
                      ha="left", va="top", fontsize=7, color=colour,
                      rotation=90 if (end - start) < 0.08 * max(t_end, 1e-9) else 0,
                      clip_on=True)
        if kind not in kinds:
            kinds.append(kind)
    for ax in panels:
        ax.grid(True, linewidth=0.4, alpha=0.6)

    handles = [Line2D([], [], color="black", linewidth=1.2,
                      label="$c_F$ distance to goal"),
               Line2D([], [], color=EDGE_COLOUR, linewidth=1.0,
                      label="max edge distortion")]
    if ax_a is not None:
        handles += [Line2D([], [], color="#1f77b4", linewidth=1.0, label="observation age"),
                    Line2D([], [], color="#ff7f0e", linewidth=1.0, label="command age")]
    for kind in kinds:
        handles.append(Patch(facecolor=WINDOW_COLOURS.get(kind, OTHER_WINDOW_COLOUR),
                             alpha=0.35, label="%s window" % kind))
    fig.legend(handles=handles, loc="lower center", ncol=len(handles),
               fontsize=8, frameon=False)
    scenario = plan["scenario"] or (summary or {}).get("scenario") or "run"
    title = make_title(scenario, summary)
    if windows:
        title += " (%d fault window%s)" % (len(windows),
                                           "" if len(windows) == 1 else "s")
    fig.suptitle(title, fontsize=11)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    out_dir = os.path.dirname(os.path.abspath(out_path))
    os.makedirs(out_dir, exist_ok=True)
    fig.savefig(out_path, dpi=120)
    plt.close(fig)


# --------------------------------------------------------------------------


def main(argv=None):
    ap = argparse.ArgumentParser(
        prog=PROG, description="Plot a herd run (XY trajectory picture).")
    ap.add_argument("run_dir", metavar="RUN_DIR",
                    help="directory holding plan.json and trajectory.csv")
    ap.add_argument("--out", metavar="FILE",
                    help="output image (default RUN_DIR/trajectory.png)")
    ap.add_argument("--timeline", metavar="FILE",
                    help="timeline image (default RUN_DIR/timeline.png)")
    args = ap.parse_args(argv)

    run_dir = args.run_dir
    out_path = args.out or os.path.join(run_dir, "trajectory.png")
    timeline_path = args.timeline or os.path.join(run_dir, "timeline.png")
    try:
        if not os.path.isdir(run_dir):
            raise InputError("missing run directory: %s" % run_dir)
        plan_path = os.path.join(run_dir, "plan.json")
        plan = load_plan(plan_path)
        traj = load_trajectory(os.path.join(run_dir, "trajectory.csv"))
        summary = _load_json(os.path.join(run_dir, "summary.json"),
                             required=False)
        edges = formation_edges(plan_path, plan["edges"], traj["sheep_ids"])
        dt = (summary or {}).get("dt")
        if not _is_num(dt):
            dt = float(traj["t"][1] - traj["t"][0]) if len(traj["t"]) > 1 else 0.01
        ages = load_ages(os.path.join(run_dir, "ages.csv"), float(dt))
    except InputError as e:
        print("%s: %s" % (PROG, e), file=sys.stderr)
        return 2
    plot(plan, traj, summary, edges, out_path)
    print(out_path)
    plot_timeline(plan, traj, summary, edges, timeline_path, ages)
    print(timeline_path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
