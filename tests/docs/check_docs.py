#!/usr/bin/env python3
"""The docs test: fails when a reference page in docs/ and the code disagree.

- every key the scenario loader accepts is in docs/scenario.md's key tables, and every key listed
  there is accepted (the same for the fault plan and docs/faults.md); the accepted keys are the
  loaders' own list, printed by herd_doc_keys;
- every option of every --help (herd and each subcommand, herd-world, herd-sheep, herd-sheepdog)
  appears in that command's section of docs/cli.md;
- every relative link in README.md and docs/*.md resolves (file and, for .md files, heading).
"""
import argparse
import pathlib
import re
import subprocess
import sys

HERD_SUBCOMMANDS = ["run", "keys", "sweep", "view", "export", "plan", "check", "generate"]


def key_tables(page):
    """First-column `names` of every table whose header's first cell is 'key'."""
    keys, in_table = set(), False
    for line in page.read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")] if line.startswith("|") else None
        if cells is None:
            in_table = False
        elif cells[0].lower() == "key":
            in_table = True
        elif in_table and not set(cells[0]) <= set("-: "):
            m = re.fullmatch(r"`([^`]+)`", cells[0])
            if not m:
                raise SystemExit(f"{page}: key table row without a `key` in its first cell: {line}")
            keys.add(m.group(1))
    return keys


def check_keys(root, keys_tool, problems):
    out = subprocess.run([keys_tool], check=True, capture_output=True, text=True).stdout
    accepted = {"scenario": set(), "faults": set()}
    for line in out.splitlines():
        kind, path = line.split(" ", 1)
        accepted[kind].add(path)
    for kind, page in (("scenario", "docs/scenario.md"), ("faults", "docs/faults.md")):
        documented = key_tables(root / page)
        for k in sorted(accepted[kind] - documented):
            problems.append(f"{page}: the loader accepts `{k}`, the page does not document it")
        for k in sorted(documented - accepted[kind]):
            problems.append(f"{page}: documents `{k}`, which the loader does not accept")


def help_options(argv):
    res = subprocess.run(argv, capture_output=True, text=True, timeout=20)
    if res.returncode != 0:
        raise SystemExit(f"{' '.join(argv)} exited {res.returncode}: {res.stderr.strip()}")
    opts = set()
    for line in res.stdout.splitlines():
        m = re.match(r"\s+(?:-\w,\s*)?(--[a-z][a-z0-9-]*)", line)
        if m:
            opts.add(m.group(1))
    return opts


def cli_sections(page):
    """Section text of docs/cli.md by its heading's command, e.g. 'herd run', 'herd-world'."""
    sections, current = {}, None
    for line in page.read_text().splitlines():
        m = re.match(r"#{2,3} `?([a-z][a-z -]*?)`?\s*$", line)
        if m:
            current = m.group(1).strip()
            sections[current] = ""
        elif current:
            sections[current] += line + "\n"
    return sections


def check_cli(root, binaries, problems):
    page = root / "docs/cli.md"
    sections = cli_sections(page)
    commands = [("herd", [binaries["herd"], "--help"])]
    commands += [(f"herd {s}", [binaries["herd"], s, "--help"]) for s in HERD_SUBCOMMANDS]
    commands += [(name, [binaries[key], "--help"])
                 for name, key in (("herd-world", "world"), ("herd-sheep", "sheep"), ("herd-sheepdog", "sheepdog"))]
    for name, argv in commands:
        if name not in sections:
            problems.append(f"docs/cli.md: no section '## {name}'")
            continue
        for opt in sorted(help_options(argv)):
            if not re.search(re.escape(opt) + r"(?![a-z0-9-])", sections[name]):
                problems.append(f"docs/cli.md: section '{name}' does not mention {opt} (in `{' '.join(argv[1:])}`)")


def slug(heading):
    s = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return s.replace(" ", "-")


def anchors(md):
    return {slug(re.sub(r"`", "", m.group(1))) for m in re.finditer(r"^#+ (.+)$", md.read_text(), re.M)}


def check_links(root, problems):
    pages = [root / "README.md"] + sorted((root / "docs").glob("*.md"))
    for page in pages:
        text = re.sub(r"```.*?```", "", page.read_text(), flags=re.S)
        for target in re.findall(r"\]\(([^)\s]+)\)", text):
            if re.match(r"[a-z]+:", target):
                continue
            if "shared/" in target:
                problems.append(f"{page.relative_to(root)}: links {target}: a clone has no such file")
            path, _, anchor = target.partition("#")
            dest = (page.parent / path).resolve() if path else page
            if not dest.exists():
                problems.append(f"{page.relative_to(root)}: link {target}: no such file")
            elif anchor and dest.suffix == ".md" and anchor not in anchors(dest):
                problems.append(f"{page.relative_to(root)}: link {target}: no heading #{anchor} in {path or page.name}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--root", required=True)
    ap.add_argument("--keys", required=True, help="the herd_doc_keys binary")
    for b in ("herd", "world", "sheep", "sheepdog"):
        ap.add_argument(f"--{b}")
    a = ap.parse_args()
    root = pathlib.Path(a.root)
    problems = []
    check_keys(root, a.keys, problems)
    binaries = {"herd": a.herd, "world": a.world, "sheep": a.sheep, "sheepdog": a.sheepdog}
    if all(binaries.values()):
        check_cli(root, binaries, problems)
    else:
        print("note: built without the DDS binaries: docs/cli.md is not checked")
    check_links(root, problems)
    for p in problems:
        print(p)
    print(f"{len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
