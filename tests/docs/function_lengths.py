#!/usr/bin/env python3
"""The length of every C++ function in some directories, from its signature to its closing brace.

Prints the functions longer than --max lines (file:line, name, length) and exits 1 when there
are any, 0 otherwise; --all prints every function. The parser knows C++ well enough for this
project's code: comments, strings and character literals are skipped, braces are counted per
scope (namespace, class, function, block), and a constructor's member initialisers in braces
belong to its signature.
"""
import argparse
import pathlib
import re
import sys

SOURCE_SUFFIXES = {".cpp", ".hpp", ".h", ".cc"}
TYPE_HEAD = re.compile(r"\b(class|struct|union|enum|namespace)\b[^()]*$")
FUNCTION_TAIL = re.compile(r"(\)|\bconst|\boverride|\bfinal|\bnoexcept|\bmutable|->\s*[\w:<>,\s*&]+)\s*$")


def strip(text):
    """The text with comments, string and character literals blanked, line breaks kept."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(c + " " * (min(j, n) - i - 1) + (c if j < n else ""))
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(text):
    """(name, first line, last line) of every function body outside another function."""
    code = strip(text)
    scopes = []  # (kind, start line, name) per open brace
    head, head_line, found = "", None, []
    line = 1
    for c in code:
        if c == "\n":
            line += 1
        if c == "{":
            inside_function = any(k == "function" for k, _, _ in scopes)
            kind, name = "block", ""
            if not inside_function:
                h = head.strip()
                init_list = re.search(r"\)\s*:[^;]*$", h) and re.search(r"[\w>]\s*$", h) and not FUNCTION_TAIL.search(h)
                if h.startswith("#") or h.endswith("="):
                    kind = "block"
                elif init_list:
                    kind = "init"
                elif TYPE_HEAD.search(h):
                    kind = "type"
                elif "(" in h and FUNCTION_TAIL.search(h) and "=" not in h.split("(")[0]:
                    kind = "function"
                    m = re.search(r"([\w:~<>]+|operator\s*[^\s(]+)\s*\(", h)
                    name = m.group(1) if m else h[:40]
            scopes.append((kind, head_line or line, name))
            if kind != "init":
                head, head_line = "", None
        elif c == "}":
            kind, start, name = scopes.pop() if scopes else ("block", line, "")
            if kind == "function":
                found.append((name, start, line))
            if kind != "init":
                head, head_line = "", None
        elif c == ";" and not (scopes and scopes[-1][0] == "init"):
            head, head_line = "", None
        else:
            if head_line is None and not c.isspace():
                head_line = line
            if c == "\n" and head.lstrip().startswith("#"):
                head, head_line = "", None  # a preprocessor line ends with its line
            else:
                head += c
    return found


SAMPLE = """// a sample
namespace x {
struct S {
  int f() const { return 1; }
};
S::S(int a) : a_{a}, b_(R"(})") {
  auto g = [](int) { return '}'; };
}
int long_one() {
""" + "  ;\n" * 80 + """}
}  // namespace x
"""


def self_test():
    """The parser on a sample it must get right; 0 when it does."""
    got = [(name, last - first + 1) for name, first, last in functions(SAMPLE)]
    want = [("f", 1), ("S::S", 3), ("long_one", 82)]
    if got != want:
        print(f"function_lengths: self-test: found {got}, expected {want}", file=sys.stderr)
        return 1
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dirs", nargs="*", type=pathlib.Path)
    parser.add_argument("--self-test", action="store_true", help="check the parser on a sample, then the dirs")
    parser.add_argument("--max", type=int, default=80, help="the longest a function may be, in lines")
    parser.add_argument("--all", action="store_true", help="print every function, not only the long ones")
    args = parser.parse_args()
    if args.self_test and self_test():
        return 1
    long_ones = 0
    for d in args.dirs:
        if not d.is_dir():
            print(f"function_lengths: {d}: no such directory", file=sys.stderr)
            return 2
        for path in sorted(p for p in d.rglob("*") if p.suffix in SOURCE_SUFFIXES and p.is_file()):
            for name, first, last in functions(path.read_text(encoding="utf-8", errors="replace")):
                length = last - first + 1
                if length > args.max:
                    long_ones += 1
                if length > args.max or args.all:
                    print(f"{path}:{first}: {name} {length} lines")
    if long_ones:
        print(f"function_lengths: {long_ones} function(s) longer than {args.max} lines", file=sys.stderr)
    return 1 if long_ones else 0


if __name__ == "__main__":
    sys.exit(main())
