#!/usr/bin/env python3
"""The docs test: fails when a reference page in docs/ and the code disagree.

- every key the scenario loader accepts is in docs/scenario.md's key tables, and every key listed
  there is accepted (the same for the fault plan and docs/faults.md); the accepted keys are the
  loaders' own list, printed by herd_doc_keys;
- every option of every --help (herd and each subcommand, herd-world, herd-sheep, herd-sheepdog)
  appears in that command's section of docs/cli.md;
- every relative link in README.md and docs/*.md resolves (file and, for .md files, heading);
- every environment variable the C++ and Python sources read (getenv, os.environ, and every
  "HERD_..." name they spell) is in docs/cli.md's environment table, and every variable there is
  read;
- every option of the scripts and tools (TOOLS below: their argument parsers, or --help) appears
  in the section of its page, and every option in an `option` table of that section is the tool's;
- every image under docs/img is linked from a page, and every page of docs/ from docs/README.md;
- the in-process commands of docs/README.md's path still print what the page quotes;
- the Python agents' parser (python/herd/__init__.py) takes every flag of herd-sheep, as
  docs/python.md says, so that the start line herd run prints works with a Python sheep.
The keys of summary.json against docs/outputs.md are checked by check_summary_keys.py, which
runs herd.
"""
import argparse
import pathlib
import re
import subprocess
import sys

HERD_SUBCOMMANDS = ["run", "keys", "sweep", "view", "export", "plan", "check", "generate"]


def table_cells(line):
    """The cells of a markdown table row (None for another line); `\\|` is not a separator."""
    if not line.startswith("|"):
        return None
    return [c.strip().replace("\\|", "|") for c in re.split(r"(?<!\\)\|", line.strip().strip("|"))]


def first_column(text, header):
    """First cells of the rows of every table whose header's first cell is `header`."""
    cells_out, in_table = [], False
    for line in text.splitlines():
        cells = table_cells(line)
        if cells is None:
            in_table = False
        elif cells[0].lower() == header:
            in_table = True
        elif in_table and not set(cells[0]) <= set("-: "):
            cells_out.append(cells[0])
    return cells_out


def key_tables(page):
    """First-column `names` of every table whose header's first cell is 'key'."""
    keys, in_table = set(), False
    for line in page.read_text().splitlines():
        cells = table_cells(line)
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


SOURCE_DIRS = ["common", "world", "herd", "agents", "sheepdog", "python", "examples"]
SOURCE_SUFFIXES = {".cpp", ".hpp", ".c", ".h", ".py"}


def read_variables(root):
    """Environment variables the C++ and Python sources read, by name: {name: a file reading it}."""
    found = {}
    pattern = re.compile(r'(?:getenv|environ\.get|environ\[|setenv)\(?\s*"([A-Z][A-Z0-9_]*)"|"(HERD_[A-Z0-9_]+)"')
    for d in SOURCE_DIRS:
        for f in sorted((root / d).rglob("*")):
            if f.suffix in SOURCE_SUFFIXES and f.is_file():
                for m in pattern.finditer(f.read_text(errors="replace")):
                    found.setdefault(m.group(1) or m.group(2), str(f.relative_to(root)))
    return found


def check_environment(root, problems):
    page = root / "docs/cli.md"
    text = page.read_text()
    section = text[text.index("## Environment"):] if "## Environment" in text else ""
    documented = set()
    for cell in first_column(section, "variable"):
        documented.update(re.findall(r"`([A-Z][A-Z0-9_]*)`", cell))
    read = read_variables(root)
    for name in sorted(set(read) - documented):
        problems.append(f"docs/cli.md: {read[name]} reads the environment variable {name}, which the "
                        "'Environment' table does not list")
    for name in sorted(documented - set(read)):
        problems.append(f"docs/cli.md: the 'Environment' table lists {name}, which no C++ or Python source reads")


# Each script and tool, the page that documents it and the heading of its section there.
TOOLS = [
    ("scripts/bench.sh", "docs/performance.md", "`./scripts/bench.sh`"),
    ("scripts/netns-cluster.sh", "docs/deployment.md", "Hosts emulated with network namespaces"),
    ("docker/run-local.sh", "docs/deployment.md", "One container per process: `run-local.sh`"),
    ("scripts/gen-compose.sh", "docs/deployment.md", "Compose files"),
    ("scripts/gen-k8s.sh", "docs/deployment.md", "Kubernetes"),
    ("scripts/plot_sweep.py", "docs/sweeps.md", "Plots of any axis against any metric"),
    ("scripts/plot_run.py", "docs/outputs.md", "The plots: `scripts/plot_run.py`"),
    ("herd-static-endpoints", "docs/static-discovery.md", "Using it by hand"),
]
OPTION = r"--[a-z][a-z0-9-]*"


def tool_options(root, tool, binaries):
    """The options a tool takes, from its own parser: the case arms (and `= --x` tests) of a shell
    script, add_argument of a Python script, --help of a binary. --help itself is left out."""
    if not tool.startswith(("scripts/", "docker/")):
        if not binaries.get(tool):
            return None
        return help_options([binaries[tool], "--help"]) - {"--help"}
    text = (root / tool).read_text()
    if tool.endswith(".py"):
        opts = set(re.findall(r'add_argument\(\s*"(' + OPTION + ')"', text))
    else:
        opts = set(re.findall(r"^\s*(?:-\w\|)?(" + OPTION + r")(?:\|" + OPTION + r")*\)", text, re.M))
        opts |= set(re.findall(r'= (' + OPTION + r') \]', text))
        for arm in re.findall(r"^\s*((?:" + OPTION + r"\|)+" + OPTION + r")\)", text, re.M):
            opts.update(arm.split("|"))
    return opts - {"--help"}


def section(text, heading):
    """From the heading (any level) to the next heading of the same or a higher level."""
    m = re.search(r"^(#+) " + re.escape(heading) + r"\s*$", text, re.M)
    if not m:
        return None
    rest = text[m.end():]
    end = re.search(r"^#{1," + str(len(m.group(1))) + r"} ", rest, re.M)
    return rest[:end.start()] if end else rest


def mentions(text, opt):
    return re.search(re.escape(opt) + r"(?![a-z0-9-])", text) is not None


def check_tools(root, binaries, problems):
    for tool, page, heading in TOOLS:
        opts = tool_options(root, tool, binaries)
        if opts is None:
            print(f"note: {tool} not built: its options are not checked")
            continue
        if not opts:
            problems.append(f"{tool}: no options found in its parser (the docs test reads them from it)")
        text = section((root / page).read_text(), heading)
        if text is None:
            problems.append(f"{page}: no section '{heading}', where {tool} is documented")
            continue
        for opt in sorted(opts):
            if not mentions(text, opt):
                problems.append(f"{page}: section '{heading}' does not mention {opt} of {tool}")
        for cell in first_column(text, "option"):
            for opt in re.findall(OPTION, cell):
                if opt != "--help" and opt not in opts:
                    problems.append(f"{page}: section '{heading}' documents {opt}, which {tool} does not take")


def check_images(root, problems):
    linked = set()
    pages = [root / "README.md"] + sorted((root / "docs").glob("*.md"))
    for page in pages:
        for target in re.findall(r"\]\(([^)\s]+)\)", page.read_text()):
            if not re.match(r"[a-z]+:", target):
                linked.add((page.parent / target.partition("#")[0]).resolve())
    for img in sorted((root / "docs/img").rglob("*")):
        if img.suffix in (".png", ".svg", ".jpg", ".gif") and img.resolve() not in linked:
            problems.append(f"{img.relative_to(root)}: linked from no page (link it where it belongs, or delete it)")


def check_index(root, problems):
    index = root / "docs/README.md"
    if not index.exists():
        problems.append("docs/README.md: missing (the index of every page)")
        return
    linked = {t.partition("#")[0] for t in re.findall(r"\]\(([^)\s]+)\)", index.read_text())}
    for page in sorted((root / "docs").glob("*.md")):
        if page.name != "README.md" and page.name not in linked:
            problems.append(f"docs/README.md: does not link {page.name} (every page is in its index)")


def normalised(text):
    return re.sub(r"\s+", " ", text.replace("`", ""))


def tutorial_steps(root, tmp):
    """(argv, phrases): commands of docs/README.md's path, run in `tmp`, and what the page quotes
    of their output. The fault plan is the page's own yaml block."""
    page = (root / "docs/README.md").read_text()
    block = re.search(r"```yaml\n(.*?)```", page, re.S).group(1)
    (tmp / "delay.yaml").write_text("\n".join(line[3:] for line in block.splitlines()) + "\n")
    open_field = str((root / "scenarios/open_field.yaml").resolve())
    return [
        (["generate", "--sheep", "9", "--out", "my9.yaml"], ["wrote my9.yaml (check it with: herd check my9.yaml)"]),
        (["check", "my9.yaml"], ["scenario 'gen_grid_coleader_9' is valid",
                                 "3-coleader, 9 sheep, 15 edges (2N-3 = 15), minimally persistent",
                                 "R_F 1.4142 m", "eps 1.50 m"]),
        (["run", "my9.yaml", "--in-process", "--no-plot", "--out", "r9"],
         ["== gen_grid_coleader_9: goal reached ==", "30.50 s"]),
        (["run", open_field, "--in-process", "--no-plot", "--out", "of"],
         ["== open_field: goal reached ==", "simulated time 58.13 s"]),
        (["run", open_field, "--faults", "delay.yaml", "--in-process", "--no-plot", "--out", "delay"],
         ["71.92 s", "distortion max 0.4064", "contacts 137"]),
    ]


def check_tutorial(root, herd, problems):
    import tempfile
    page = normalised((root / "docs/README.md").read_text())
    with tempfile.TemporaryDirectory() as tmp:
        for argv, phrases in tutorial_steps(root, pathlib.Path(tmp)):
            res = subprocess.run([str(pathlib.Path(herd).resolve())] + argv, cwd=tmp, capture_output=True, text=True, timeout=60)
            out = normalised(res.stdout + res.stderr)
            for phrase in phrases:
                if phrase not in page:
                    problems.append(f"docs/README.md: the test expects the page to quote '{phrase}'")
                elif phrase not in out:
                    problems.append(f"docs/README.md: quotes '{phrase}', which `herd {' '.join(argv)}` no longer prints")


def check_python_flags(root, sheep, problems):
    text = (root / "python/herd/__init__.py").read_text()
    python = set(re.findall(r'add_argument\(\s*"(' + OPTION + ')"', text)) | {"--help"}
    for opt in sorted(help_options([sheep, "--help"]) - python):
        problems.append(f"python/herd/__init__.py: argument_parser lacks {opt}, which herd-sheep takes "
                        "(docs/python.md: the Python sheep takes herd-sheep's flags)")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--root", required=True)
    ap.add_argument("--keys", required=True, help="the herd_doc_keys binary")
    for b in ("herd", "world", "sheep", "sheepdog", "static-endpoints"):
        ap.add_argument(f"--{b}")
    a = ap.parse_args()
    root = pathlib.Path(a.root)
    problems = []
    check_keys(root, a.keys, problems)
    binaries = {"herd": a.herd, "world": a.world, "sheep": a.sheep, "sheepdog": a.sheepdog}
    if all(binaries.values()):
        check_cli(root, binaries, problems)
        check_tutorial(root, a.herd, problems)
        check_python_flags(root, a.sheep, problems)
    else:
        print("note: built without the DDS binaries: docs/cli.md is not checked")
    check_links(root, problems)
    check_environment(root, problems)
    check_tools(root, {"herd-static-endpoints": a.static_endpoints}, problems)
    check_images(root, problems)
    check_index(root, problems)
    for p in problems:
        print(p)
    print(f"{len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
