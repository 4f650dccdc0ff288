#!/usr/bin/env python3
"""The length of every C++, Python and JavaScript function in some directories.

Prints the functions longer than --max lines (file:line, name, length) and exits 1 when there
are any, 0 otherwise; --all prints every function; a file that does not parse is bad input
(exit 2). node_modules directories are skipped.

C++ (.cpp .hpp .h .cc): from the signature to the closing brace, functions outside another
function (a lambda counts within its function). The parser knows C++ well enough for this
project's code: comments, strings and character literals are skipped, braces are counted per
scope (namespace, class, function, block), and a constructor's member initialisers in braces
belong to its signature.

Python (.py): every def, methods and nested defs too, from its def line to the last line of its
body (Python's own parser; decorators, trailing comments and blank lines do not count). A nested
def counts within its parent and again on its own.

JavaScript (.js .mjs): every function with a brace body (function declarations and
expressions, class and object methods, arrow functions with braces), nested ones too, from the
line of its parameters to its closing brace. Comments, strings, template literal text and
regular expression literals are blanked before braces are counted; the code inside a template's
${...} is kept.
"""
import argparse
import ast
import pathlib
import re
import sys
import tempfile

CPP_SUFFIXES = {".cpp", ".hpp", ".h", ".cc"}
TYPE_HEAD = re.compile(r"\b(class|struct|union|enum|namespace)\b[^()]*$")
FUNCTION_TAIL = re.compile(r"(\)|\bconst|\boverride|\bfinal|\bnoexcept|\bmutable|->\s*[\w:<>,\s*&]+)\s*$")


def blank(s):
    """s with every character but a line break turned into a space."""
    return re.sub(r"[^\n]", " ", s)


def comment_end(text, i):
    """Where a // or /* */ comment starting at i ends (C++ and JavaScript alike); None: no comment."""
    if text.startswith("//", i):
        j = text.find("\n", i)
        return len(text) if j < 0 else j
    if text.startswith("/*", i):
        j = text.find("*/", i + 2)
        return len(text) if j < 0 else j + 2
    return None


def strip(text):
    """The text with comments, string and character literals blanked, line breaks kept."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if (j := comment_end(text, i)) is not None:
            out.append(blank(text[i:j]))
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


JS_SUFFIXES = {".js", ".mjs"}
PY_SUFFIXES = {".py"}
JS_KEYWORDS_BEFORE_PAREN = {"if", "for", "while", "switch", "catch", "with", "return", "typeof", "await", "in", "of"}
# After one of these a "/" starts a regular expression, after anything else it divides.
JS_REGEX_AFTER = set("(,=:[!&|?{};+-*%<>~^")
JS_REGEX_AFTER_WORDS = {"return", "typeof", "case", "do", "else", "in", "of", "new", "delete", "void", "throw", "yield", "await"}


def js_regex_allowed(out):
    """Whether a "/" after the code in out starts a regular expression literal."""
    prev = "".join(out[-64:]).rstrip()
    if not prev:
        return True
    if prev[-1] in JS_REGEX_AFTER:
        return True
    m = re.search(r"[A-Za-z_$][\w$]*$", prev)
    return bool(m) and m.group(0) in JS_REGEX_AFTER_WORDS


def js_skip_quoted(text, i, quote):
    """The index after the string literal opened at i by quote."""
    j, n = i + 1, len(text)
    while j < n and text[j] != quote and text[j] != "\n":
        j += 2 if text[j] == "\\" else 1
    return min(j + 1, n)


def js_skip_regex(text, i):
    """The index after the regular expression literal (and its flags) opened at i."""
    j, n, in_class = i + 1, len(text), False
    while j < n and text[j] != "\n":
        c = text[j]
        if c == "\\":
            j += 2
            continue
        if c == "[":
            in_class = True
        elif c == "]":
            in_class = False
        elif c == "/" and not in_class:
            j += 1
            break
        j += 1
    while j < n and (text[j].isalnum() or text[j] == "_"):
        j += 1
    return min(j, n)


def strip_js(text):
    """The JavaScript text with comments, strings, template text and regex literals blanked.

    The code inside a template literal's ${...} is kept (it may hold functions); line breaks
    are kept everywhere so line numbers stay right.
    """
    out, i, n = [], 0, len(text)
    braces = []  # per open brace in code: "code", or "template" for a ${ of a template literal
    in_template = False
    while i < n:
        c = text[i]
        if in_template:
            if c == "\\":
                out.append(blank(text[i:i + 2]))
                i += 2
            elif c == "`":
                out.append(" ")
                in_template, i = False, i + 1
            elif text.startswith("${", i):
                out.append("  ")
                braces.append("template")
                in_template, i = False, i + 2
            else:
                out.append(blank(c))
                i += 1
        elif (j := comment_end(text, i)) is not None:
            out.append(blank(text[i:j]))
            i = j
        elif c in "\"'":
            j = js_skip_quoted(text, i, c)
            out.append(blank(text[i:j]))
            i = j
        elif c == "`":
            out.append(" ")
            in_template, i = True, i + 1
        elif c == "/" and js_regex_allowed(out):
            j = js_skip_regex(text, i)
            out.append(blank(text[i:j]))
            i = j
        elif c == "{":
            braces.append("code")
            out.append(c)
            i += 1
        elif c == "}" and braces and braces[-1] == "template":
            braces.pop()
            out.append(" ")
            in_template, i = True, i + 1
        else:
            if c == "}" and braces:
                braces.pop()
            out.append(c)
            i += 1
    return "".join(out)


def js_open_paren(code, close):
    """The index of the "(" that matches the ")" at close, or -1."""
    depth = 0
    for k in range(close, -1, -1):
        if code[k] == ")":
            depth += 1
        elif code[k] == "(":
            depth -= 1
            if depth == 0:
                return k
    return -1


def js_function_name(code, brace):
    """The name of the function whose body opens at brace, or None when the brace opens none."""
    before = code[:brace].rstrip()
    if before.endswith("=>"):
        params = before[:-2].rstrip()
        if params.endswith(")"):
            open_paren = js_open_paren(params, len(params) - 1)
            params = params[:open_paren] if open_paren >= 0 else ""
        else:
            params = re.sub(r"[A-Za-z_$][\w$]*$", "", params)
        m = re.search(r"([A-Za-z_$][\w$.]*)\s*[:=]\s*(async\s*)?$", params.rstrip())
        return m.group(1) if m else "<arrow>"
    if not before.endswith(")"):
        return None
    open_paren = js_open_paren(before, len(before) - 1)
    if open_paren < 0:
        return None
    head = before[:open_paren].rstrip()
    m = re.search(r"\bfunction\b\s*\*?\s*([A-Za-z_$][\w$]*)?$", head)
    if m:
        if m.group(1):
            return m.group(1)
        named = re.search(r"([A-Za-z_$][\w$.]*)\s*[:=]\s*(async\s+)?function\b\s*\*?$", head)
        return named.group(1) if named else "<function>"
    m = re.search(r"(?:^|[\s{};,*])([A-Za-z_$][\w$]*|\[[^\]]*\])$", head)
    if m and m.group(1) not in JS_KEYWORDS_BEFORE_PAREN and m.group(1) != "function":
        return m.group(1)  # a method of a class or an object literal
    return None


def js_functions(text):
    """(name, first line, last line) of every JavaScript function with a brace body, nested ones too.

    A function starts on the line of its name or parameters and ends at its closing brace.
    """
    code = strip_js(text)
    opened, found, line = [], [], 1
    for k, c in enumerate(code):
        if c == "\n":
            line += 1
        elif c == "{":
            name = js_function_name(code, k)
            first = None
            if name is not None:
                before = code[:k].rstrip()
                start = js_open_paren(before, len(before) - 1) if before.endswith(")") else len(before) - 1
                # the line of the signature: where the statement holding the parameters starts
                first = line - code.count("\n", max(start, 0), k)
            opened.append((name, first))
        elif c == "}" and opened:
            name, first = opened.pop()
            if name is not None:
                found.append((name, first, line))
    return sorted(found, key=lambda f: f[1])


def py_functions(text, path="<sample>"):
    """(name, def line, last line of the body) of every Python def, methods and nested ones too.

    A nested def counts within its parent and again on its own.
    """
    found = []
    for node in ast.walk(ast.parse(text, filename=str(path))):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            found.append((node.name, node.lineno, node.end_lineno))
    return sorted(found, key=lambda f: f[1])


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

PY_SAMPLE = '''"""a sample: "def not_a_function():" in a docstring"""
import functools


@functools.cache
def short(a):
    """{ def fake(): }"""
    return a


class C:
    def method(self):
        def nested():
            return 1

        return nested()

    async def later(self):
        pass


def long_one():
''' + "    x = 1\n" * 80 + '''    # a comment after the body does not count

'''

JS_SAMPLE = r"""// a sample: function fake() { in a comment
/* function fake2() { */
import x from './x.mjs';

function short(a) {
  // } a closing brace in a comment
  const s = "}{" + '{' + `${a ? '}' : `{${a}`}}` + /[{}]\/}/g.source;
  const t = `} ${a} {{ function fake3() {` + `${"}"}`;
  return s.length / 2 / 1;
}

const arrow = async (a, b) => {
  if (a) { return b; }
  /* } */ a = a / 2; /* { */
  for (const k of [1, 2]) { a += k; }
  return a;
};

class K extends Object {
  constructor(v) {
    super();
    this.v = { a: 1, b: [2] };
  }
  static make() { return new K(1); }
  get value() { return this.v; }
}

const obj = {
  method(y) { return y; },
  prop: function (z) { return z; },
};

[1, 2].map((v) => {
  return v;
});

function long_one() {
""" + "  x();\n" * 80 + """}
"""


def self_test():
    """The parsers on samples they must get right, each with a too-long function; 0 when they do."""
    cases = [
        ("C++", functions(SAMPLE), [("f", 1), ("S::S", 3), ("long_one", 82)]),
        ("Python", py_functions(PY_SAMPLE),
         [("short", 3), ("method", 5), ("nested", 2), ("later", 2), ("long_one", 81)]),
        ("JavaScript", js_functions(JS_SAMPLE),
         [("short", 6), ("arrow", 6), ("constructor", 4), ("make", 1), ("value", 1), ("method", 1),
          ("prop", 1), ("<arrow>", 3), ("long_one", 82)]),
    ]
    failed = 0
    for language, found, want in cases:
        got = [(name, last - first + 1) for name, first, last in found]
        if got != want:
            print(f"function_lengths: self-test ({language}): found {got}, expected {want}", file=sys.stderr)
            failed = 1
    return failed


def file_functions(path):
    """(name, first line, last line) of the functions of the source file at path, by its language."""
    text = path.read_text(encoding="utf-8", errors="replace")
    if path.suffix in PY_SUFFIXES:
        return py_functions(text, path)
    if path.suffix in JS_SUFFIXES:
        return js_functions(text)
    return functions(text)


def source_files(d):
    """The C++, Python and JavaScript files under d, outside node_modules, sorted."""
    suffixes = CPP_SUFFIXES | PY_SUFFIXES | JS_SUFFIXES
    return sorted(p for p in d.rglob("*")
                  if p.suffix in suffixes and p.is_file() and "node_modules" not in p.parts)


def report(paths, longest, every=False):
    """The lines to print for the files at paths, and how many functions are longer than longest.

    Raises SyntaxError for a Python file that does not parse.
    """
    lines, long_ones = [], 0
    for path in paths:
        for name, first, last in file_functions(path):
            length = last - first + 1
            if length > longest:
                long_ones += 1
            if length > longest or every:
                lines.append(f"{path}:{first}: {name} {length} lines")
    return lines, long_ones


def self_test_report():
    """The samples written to files and scanned as the dirs are: each too-long one reported; 0 when so."""
    with tempfile.TemporaryDirectory() as d:
        paths = []
        for name, text in (("sample.cpp", SAMPLE), ("sample.py", PY_SAMPLE), ("sample.mjs", JS_SAMPLE)):
            paths.append(pathlib.Path(d) / name)
            paths[-1].write_text(text, encoding="utf-8")
        lines, long_ones = report(source_files(pathlib.Path(d)), 80)
        got = [line[len(d) + 1:] for line in lines]
    want = ["sample.cpp:9: long_one 82 lines", "sample.mjs:37: long_one 82 lines", "sample.py:22: long_one 81 lines"]
    if got != want or long_ones != 3:
        print(f"function_lengths: self-test (report): printed {got}, expected {want}", file=sys.stderr)
        return 1
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dirs", nargs="*", type=pathlib.Path)
    parser.add_argument("--self-test", action="store_true", help="check the parsers on samples, then the dirs")
    parser.add_argument("--max", type=int, default=80, help="the longest a function may be, in lines")
    parser.add_argument("--all", action="store_true", help="print every function, not only the long ones")
    args = parser.parse_args()
    if args.self_test and (self_test() or self_test_report()):
        return 1
    long_ones = 0
    for d in args.dirs:
        if not d.is_dir():
            print(f"function_lengths: {d}: no such directory", file=sys.stderr)
            return 2
        try:
            lines, n = report(source_files(d), args.max, args.all)
        except SyntaxError as e:
            print(f"function_lengths: {e.filename}:{e.lineno}: not valid Python: {e.msg}", file=sys.stderr)
            return 2
        long_ones += n
        for line in lines:
            print(line)
    if long_ones:
        print(f"function_lengths: {long_ones} function(s) longer than {args.max} lines", file=sys.stderr)
    return 1 if long_ones else 0


if __name__ == "__main__":
    sys.exit(main())
