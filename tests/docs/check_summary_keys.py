#!/usr/bin/env python3
"""The docs test of summary.json: fails when docs/outputs.md and real runs disagree on its keys.

Runs scenarios/open_field.yaml twice, `herd run --in-process` and `herd run` over DDS (real
processes), flattens each summary.json (nested objects joined with dots; a list or an empty
object is one key) and checks both ways against the key tables of docs/outputs.md's section
"summary.json":

- every key of either run is documented (the message names the key and the page);
- plan.json's keys are the rows of the page's plan.json table, and `herd plan` prints the same
  object with `strategy` besides;
- every documented key is in one of the runs, or (a key that only some runs have: a failure, a
  fault plan, realtime, --external) its last name is spelt as a string in the sources that write
  summary.json (world/, herd/, common/src/).

The page's notation (docs/outputs.md says it too): `{a,b}` is each of the names in braces, an
upper-case word (`NAME`, `KIND`) any name, and a key whose unit cell is `percentiles` has the
keys p50, p95, p99, max and samples below it.
"""
import argparse
import json
import pathlib
import re
import subprocess
import sys

PAGE = "docs/outputs.md"
PERCENTILES = ["p50", "p95", "p99", "max", "samples"]
WRITERS = ["world", "herd", "common/src"]
ROOT = pathlib.Path(".")


def table_rows(text):
    """(key cell, unit cell) of every row of every table whose header's first cell is 'key'."""
    rows, in_table = [], False
    for line in text.splitlines():
        if not line.startswith("|"):
            in_table = False
            continue
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", line.strip().strip("|"))]
        if cells[0].lower() == "key":
            in_table = True
        elif in_table and not set(cells[0]) <= set("-: "):
            rows.append((cells[0], cells[1] if len(cells) > 1 else ""))
    return rows


def expand(pattern):
    """`a.{b,c}.d` -> [a.b.d, a.c.d] (any number of brace groups)."""
    m = re.search(r"\{([^}]*)\}", pattern)
    if not m:
        return [pattern]
    out = []
    for alt in m.group(1).split(","):
        out += expand(pattern[:m.start()] + alt.strip() + pattern[m.end():])
    return out


def documented_keys(root):
    text = (root / PAGE).read_text()
    start = text.index("## summary.json")
    end = text.index("\n## ", start + 1)
    keys = []
    for cell, unit in table_rows(text[start:end]):
        names = re.findall(r"`([^`]+)`", cell)
        if not names:
            raise SystemExit(f"{PAGE}: a summary.json key table row without a `key`: {cell}")
        for name in names:
            for k in expand(name):
                keys += [f"{k}.{p}" for p in PERCENTILES] if unit.startswith("percentiles") else [k]
    return keys


def flatten(value, prefix=""):
    if isinstance(value, dict) and value:
        for k, v in value.items():
            yield from flatten(v, f"{prefix}{k}.")
    else:
        yield prefix[:-1]


def placeholder(segment):
    return re.fullmatch(r"[A-Z]{2,}", segment) is not None  # NAME, KIND; not R_F


def prefix_matches(key, pattern):
    """The key's segments are the pattern's first ones (upper-case words match any name)."""
    ks, ps = key.split("."), pattern.split(".")
    return len(ks) <= len(ps) and all(k == p or placeholder(p) for k, p in zip(ks, ps))


def covers(pattern, key, empty_maps):
    """A documented pattern covers a key of the same depth; an empty object (`writes_refused`
    when DDS refused nothing) is covered by the patterns below it."""
    if not prefix_matches(key, pattern):
        return False
    return len(key.split(".")) == len(pattern.split(".")) or key in empty_maps


def run_summary(herd, args, out):
    res = subprocess.run([herd, "run", str(ROOT / "scenarios/open_field.yaml"), "--no-plot", "--out", str(out)] + args,
                         capture_output=True, text=True, timeout=180)
    if res.returncode != 0:
        raise SystemExit(f"herd run {' '.join(args)} exited {res.returncode}:\n{res.stdout}\n{res.stderr}")
    return json.loads((out / "summary.json").read_text())


def written_names(root):
    names = set()
    for d in WRITERS:
        for f in (root / d).rglob("*.[ch]pp"):
            names.update(re.findall(r'"([A-Za-z_][A-Za-z0-9_]*)"', f.read_text(errors="replace")))
    return names


def check_plan(root, herd, run_dir, problems):
    text = (root / PAGE).read_text()
    start = text.index("## plan.json")
    end = text.find("\n## ", start + 1)
    documented = set()
    for line in text[start:end if end > 0 else None].splitlines()[1:]:
        m = re.match(r"\| `([^`]+)` \|", line)
        if m:
            documented.add(m.group(1))
    written = set(json.loads((run_dir / "plan.json").read_text()))
    for k in sorted(written - documented):
        problems.append(f"{PAGE}: plan.json has the key `{k}`, which the page's plan.json table does not document")
    for k in sorted(documented - written):
        problems.append(f"{PAGE}: the plan.json table documents `{k}`, which plan.json does not have")
    res = subprocess.run([herd, "plan", str(root / "scenarios/open_field.yaml")], capture_output=True, text=True,
                         timeout=60)
    printed = set(json.loads(res.stdout)) if res.returncode == 0 else set()
    if printed != written | {"strategy"}:
        problems.append(f"{PAGE}: `herd plan` should print plan.json's keys and `strategy`; it printed "
                        f"{sorted(printed)}, plan.json has {sorted(written)}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--root", required=True)
    ap.add_argument("--herd", required=True)
    ap.add_argument("--domain", required=True)
    ap.add_argument("--out", required=True, help="a scratch directory for the two runs")
    a = ap.parse_args()
    global ROOT
    root, out = pathlib.Path(a.root), pathlib.Path(a.out)
    ROOT = root
    out.mkdir(parents=True, exist_ok=True)
    patterns = documented_keys(root)
    runs = {"an in-process run": run_summary(a.herd, ["--in-process"], out / "in-process"),
            "a DDS run": run_summary(a.herd, ["--domain", a.domain], out / "dds")}
    problems, seen, empty_maps = [], set(), set()
    for what, summary in runs.items():
        keys = set(flatten(summary))
        empty_maps |= {k for k in keys if is_empty_map(summary, k)}
        seen |= keys
        for k in sorted(keys):
            if not any(covers(p, k, empty_maps) for p in patterns):
                problems.append(f"{PAGE}: summary.json of {what} (open_field) has the key `{k}`, "
                                "which the page's summary.json tables do not document")
    names = written_names(root)
    for p in sorted(set(patterns)):
        if any(covers(p, k, empty_maps) for k in seen):
            continue
        last = p.split(".")[-1]
        if placeholder(last) or last not in names:
            problems.append(f"{PAGE}: documents the summary.json key `{p}`, which neither run wrote "
                            f"and no source in {', '.join(WRITERS)} spells")
    check_plan(root, a.herd, out / "dds", problems)
    for p in problems:
        print(p)
    print(f"{len(problems)} problem(s); {len(seen)} keys in the runs, {len(set(patterns))} documented")
    return 1 if problems else 0


def is_empty_map(summary, key):
    v = summary
    for part in key.split("."):
        if not isinstance(v, dict) or part not in v:
            return False
        v = v[part]
    return isinstance(v, dict) and not v


if __name__ == "__main__":
    sys.exit(main())
