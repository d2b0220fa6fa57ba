#!/usr/bin/env python3
"""Prints the longest functions of peglab's sources and fails when one outside the
declarative tables is longer than the limit.

    scripts/function_sizes.py [--max 80] [--top 15]

C++: every function definition universal-ctags finds (its `end` field), and every doctest
TEST_CASE / SUBCASE body (brace-matched); Python: every def (ast). Lengths count the lines
from the signature to the closing brace or last statement. A function may be longer only
if scripts/function_sizes_exempt.txt names it ("path:name  why"): declarative tables such
as registrations and the pybind11 module, where splitting would scatter one list.
Exit status 0 when every other function fits, 1 otherwise (each offender printed), 2 when
ctags is missing.
"""

import argparse
import ast
import os
import re
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SKIP = ("build", ".git", "results")


def sources(ext):
    """The tracked files with these endings (git), else every such file below ROOT."""
    try:
        out = subprocess.run(["git", "-C", ROOT, "ls-files"], capture_output=True, text=True,
                             check=True).stdout.split()
    except (OSError, subprocess.CalledProcessError):
        out = [os.path.relpath(os.path.join(d, f), ROOT) for d, _, fs in os.walk(ROOT)
               for f in fs]
    return [p for p in out if p.endswith(ext) and not p.startswith(SKIP)
            and os.path.isfile(os.path.join(ROOT, p))]


def cpp_functions(files):
    """(length, path, name, line) of every C++ function ctags knows."""
    out = subprocess.run(["ctags", "--languages=C++", "--kinds-C++=f", "--fields=+ne", "-x",
                          "--_xformat=%{end} %{line} %{name} %{input}"] + files, cwd=ROOT,
                         capture_output=True, text=True, check=True).stdout
    found = []
    for row in out.splitlines():
        parts = row.split(" ", 3)
        if len(parts) == 4 and parts[0].isdigit():
            end, line, name, path = int(parts[0]), int(parts[1]), parts[2], parts[3]
            found.append((end - line + 1, path, name, line))
    return found


def test_cases(files):
    """(length, path, name, line) of every doctest TEST_CASE and SUBCASE body."""
    found = []
    for path in files:
        lines = open(os.path.join(ROOT, path), encoding="utf-8").read().split("\n")
        for i, text in enumerate(lines):
            m = re.match(r'\s*(TEST_CASE|SUBCASE)\s*\(\s*"([^"]*)"', text)
            if not m:
                continue
            depth, seen = 0, False
            for j in range(i, len(lines)):
                depth += lines[j].count("{") - lines[j].count("}")
                seen = seen or "{" in lines[j]
                if seen and depth <= 0:
                    found.append((j - i + 1, path, f'{m.group(1)}("{m.group(2)}")', i + 1))
                    break
    return found


def python_functions(files):
    """(length, path, name, line) of every Python def."""
    found = []
    for path in files:
        try:
            tree = ast.parse(open(os.path.join(ROOT, path), encoding="utf-8").read())
        except SyntaxError as e:
            sys.exit(f"function_sizes: {path}: {e}")
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                found.append((node.end_lineno - node.lineno + 1, path, node.name, node.lineno))
    return found


def exemptions():
    """{(path, name): why} from function_sizes_exempt.txt."""
    table = {}
    with open(os.path.join(HERE, "function_sizes_exempt.txt"), encoding="utf-8") as f:
        for text in f:
            text = text.split("#", 1)[0].strip()
            if text:
                place, why = (text.split(None, 1) + [""])[:2]
                path, name = place.rsplit(":", 1)
                table[(path, name)] = why
    return table


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--max", type=int, default=80, help="the longest a function may be")
    p.add_argument("--top", type=int, default=15, help="how many of the longest to print")
    a = p.parse_args()
    if shutil.which("ctags") is None:
        print("function_sizes: universal-ctags is not installed (Debian: universal-ctags)",
              file=sys.stderr)
        return 2
    cpp = sources(".cpp") + sources(".hpp")
    functions = cpp_functions(cpp) + test_cases(cpp) + python_functions(sources(".py"))
    functions.sort(reverse=True)
    exempt = exemptions()
    print(f"the {a.top} longest of {len(functions)} functions (lines):")
    for length, path, name, line in functions[:a.top]:
        note = "  (exempt: declarative)" if (path, name) in exempt else ""
        print(f"  {length:5d}  {path}:{line}  {name}{note}")
    over = [f for f in functions if f[0] > a.max and (f[1], f[2]) not in exempt]
    for length, path, name, line in over:
        print(f"TOO LONG: {path}:{line} {name} is {length} lines (at most {a.max})")
    unused = [k for k in exempt if not any((f[1], f[2]) == k for f in functions)]
    for path, name in unused:
        print(f"stale exemption: {path}:{name} (no such function)")
    return 1 if over or unused else 0


if __name__ == "__main__":
    sys.exit(main())
