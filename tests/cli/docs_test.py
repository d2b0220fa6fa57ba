#!/usr/bin/env python3
"""The docs' commands, as written (issue 25): README.md's "A short tour" runs line by line;
every other `peglab ...` / `build/cli/peglab ...` line in a fenced block of docs/*.md and
the folders' READMEs names a real subcommand and files that exist, and the cheap ones run:
list, rollout and compare in full, learn, suite and robustness with --check added (their
full runs are the suites' and the learning tests' job). Synopsis lines (`[--x]`, `<file>`)
and lines using a shell variable or brace expansion, or a file an earlier step in the text
makes (in /tmp, or the out-of-tree plugin build that install_test.sh does for real), are
checked by name only.

Runs in a scratch folder in which build/, experiments/ and examples/ link to the real
ones, so that the commands' relative paths hold and their --out folders land there.

Usage: docs_test.py BUILD_DIR SOURCE_DIR SCRATCH
"""
import glob
import os
import re
import shlex
import shutil
import subprocess
import sys

RUN_FULL = {"list", "rollout", "compare"}
RUN_CHECK = {"learn", "suite", "robustness"}


def fenced_lines(path):
    """(line number, command) of each line in a fenced block, continuations joined."""
    out, fence, pending, start = [], False, "", 0
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            if line.startswith("```"):
                fence = not fence
                continue
            if not fence:
                continue
            text = line.rstrip("\n")
            if not pending:
                start = number
            if text.endswith("\\"):
                pending += text[:-1] + " "
                continue
            out.append((start, (pending + text).strip()))
            pending = ""
    return out


def strip_comment(command):
    return re.sub(r"\s+#\s.*$", "", command)


def tour(readme):
    """The README's tour: its sh blocks after the "A short tour" heading."""
    text = open(readme, encoding="utf-8").read().split("\n")
    begin = next(i for i, t in enumerate(text) if t.startswith("## A short tour")) + 1
    end = next(i for i, t in enumerate(text) if i >= begin and t.startswith("## ")) + 1
    return [(n, c) for n, c in fenced_lines(readme) if begin < n < end]


class Checker:
    def __init__(self, build, scratch):
        self.scratch = scratch
        self.failures = []
        help_text = self.run(["build/cli/peglab", "--help"]).stdout
        self.subcommands = set(re.findall(r"^  ([a-z-]+)  ", help_text, re.M))

    def run(self, argv):
        return subprocess.run(argv, cwd=self.scratch, capture_output=True, text=True,
                              timeout=900)

    def fail(self, where, message):
        self.failures.append(f"{where}: {message}")
        print(f"FAIL {where}: {message}")

    def expect_ok(self, where, argv):
        try:
            result = self.run(argv)
        except subprocess.TimeoutExpired:
            self.fail(where, f"still running after 900 s: {' '.join(argv)}")
            return None
        if result.returncode != 0:
            self.fail(where, f"exit {result.returncode}: {' '.join(argv)}\n"
                      f"{(result.stderr or result.stdout)[-600:]}")
        return result

    def files_exist(self, where, tokens):
        for token in tokens:
            if token.endswith((".toml", ".py")) and not token.startswith(("/", "results")):
                if not os.path.exists(os.path.join(self.scratch, token)):
                    self.fail(where, f"names '{token}', which does not exist")


def run_tour(checker, readme):
    variables = {}
    for number, command in tour(readme):
        command = strip_comment(command).split(" | ")[0]
        where = f"README.md:{number}"
        assignment = re.match(r"^([A-Z]+)=(.*)$", command)
        if assignment:
            variables[assignment.group(1)] = " ".join(shlex.split(assignment.group(2)))
            continue
        for name, value in variables.items():
            command = command.replace(f"${name} ", value + " ")
        checker.expect_ok(where, shlex.split(command))


def peglab_argv(command):
    """The argument vector of a docs line that runs peglab, or None."""
    command = strip_comment(command).split(" > ")[0]
    for prefix in ("build/cli/peglab ", "peglab "):
        if command.startswith(prefix):
            return ["build/cli/peglab"] + shlex.split(command[len(prefix):])
    return None


def subcommand_of(argv):
    i = 1
    while i < len(argv) and argv[i].startswith("--"):
        i += 2 if argv[i] == "--plugin" else 1
    return argv[i] if i < len(argv) else None


def check_line(checker, where, command):
    synopsis = re.search(r"\[--|<[a-z]", command)
    # made by an earlier step the text describes: a file in /tmp, the out-of-tree plugin
    made_earlier = "/tmp/" in command or "build-plugin/" in command
    variable = "$" in command or "{" in command or made_earlier
    try:
        argv = peglab_argv(command)
    except ValueError:
        return
    if argv is None:
        return
    sub = subcommand_of(argv)
    if sub not in checker.subcommands and not synopsis:
        checker.fail(where, f"'{sub}' is not a peglab subcommand: {command}")
        return
    if synopsis or variable:
        return
    checker.files_exist(where, argv)
    if sub in RUN_FULL:
        checker.expect_ok(where, argv)
    elif sub in RUN_CHECK:
        checker.expect_ok(where, argv + ["--check"])


def prepare(build, src, scratch):
    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(scratch)
    os.symlink(os.path.abspath(build), os.path.join(scratch, "build"))
    for folder in ("experiments", "examples", "bench"):
        os.symlink(os.path.join(src, folder), os.path.join(scratch, folder))


def main():
    build, src, scratch = sys.argv[1:4]
    src = os.path.abspath(src)
    prepare(build, src, scratch)
    checker = Checker(build, scratch)
    run_tour(checker, os.path.join(src, "README.md"))
    pages = sorted(set(glob.glob(os.path.join(src, "docs", "*.md")) +
                       glob.glob(os.path.join(src, "*", "*", "README.md"))))
    checked = 0
    for page in pages:
        for number, command in fenced_lines(page):
            check_line(checker, f"{os.path.relpath(page, src)}:{number}", command)
            checked += 1
    print(f"{len(pages)} pages, {checked} fenced lines, {len(checker.failures)} failure(s)")
    return 1 if checker.failures else 0


if __name__ == "__main__":
    sys.exit(main())
