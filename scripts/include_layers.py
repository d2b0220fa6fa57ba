#!/usr/bin/env python3
"""Checks the direction of every #include "peglab/..." between peglab's library folders.

A library folder is one that holds an include/peglab folder (core, backends/box2d,
studies/learning, ...). Each is given a layer in LAYERS; a file may include headers of its
own folder, of a lower layer, or of another folder of its own layer (a study built on
another study) as long as no circle forms. An include from a lower layer to a higher one,
and any circle between folders, is reported with the including file and line, and the exit
status is 1. The executables (cli/, python/, bench/) and tests/ and examples/ sit above
every layer and are not checked. Run by run-tests.sh.

  scripts/include_layers.py            check
  scripts/include_layers.py --graph    and print each folder edge with the first include
                                       that makes it
"""
import argparse
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SKIP = {"build", "build-sanitize", "tests", "examples", ".git", "python", "bench"}
# lowest first: a folder may include only from its own layer or below
LAYERS = [
    ["core"],
    ["backends", "backends/*", "tasks/*", "policies", "learners", "stats"],
    ["plugin"],
    ["experiments"],
    ["study"],
    ["studies/*"],
    ["builtin", "distributed"],
    ["commands"],
    ["cli"],
]
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"](peglab/[^">]+)[">]')


def layer_of(folder):
    for rank, names in enumerate(LAYERS):
        for name in names:
            if name == folder or (name.endswith("/*") and
                                  folder.startswith(name[:-1]) and "/" not in folder[len(name) - 1:]):
                return rank
    return None


def library_folders():
    """Folder (relative to ROOT) -> True, for every folder holding include/peglab."""
    found = []
    for dirpath, dirnames, _ in os.walk(ROOT):
        rel = os.path.relpath(dirpath, ROOT)
        dirnames[:] = [d for d in dirnames if d not in SKIP and not d.startswith(".")]
        if "include" in dirnames and os.path.isdir(os.path.join(dirpath, "include", "peglab")):
            found.append("" if rel == "." else rel)
        if rel.endswith("include"):
            dirnames[:] = []
    return sorted(found)


def header_owners(folders):
    owners = {}
    for folder in folders:
        base = os.path.join(ROOT, folder, "include")
        for dirpath, _, files in os.walk(base):
            for f in files:
                owners[os.path.relpath(os.path.join(dirpath, f), base)] = folder
    return owners


def owning_folder(path, folders):
    best = None
    for folder in folders:
        if path.startswith(folder + "/") and (best is None or len(folder) > len(best)):
            best = folder
    return best


def edges(folders, owners):
    """(from, to) -> first (file, line) that makes it."""
    out = {}
    for dirpath, dirnames, files in os.walk(ROOT):
        dirnames[:] = [d for d in dirnames if d not in SKIP and not d.startswith(".")]
        for f in files:
            if not f.endswith((".cpp", ".hpp", ".h")):
                continue
            path = os.path.relpath(os.path.join(dirpath, f), ROOT)
            src = owning_folder(path, folders)
            if src is None:
                continue
            with open(os.path.join(ROOT, path), encoding="utf-8") as fh:
                for number, line in enumerate(fh, 1):
                    m = INCLUDE.match(line)
                    if m and m.group(1) in owners and owners[m.group(1)] != src:
                        out.setdefault((src, owners[m.group(1)]), (path, number))
    return out


def cycles(graph_edges):
    graph = {}
    for a, b in graph_edges:
        graph.setdefault(a, set()).add(b)
    found, state = [], {}

    def visit(node, stack):
        state[node] = 1
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == 1:
                found.append(stack[stack.index(nxt):] + [nxt] if nxt in stack else [node, nxt])
            elif state.get(nxt) is None:
                visit(nxt, stack + [nxt])
        state[node] = 2

    for node in sorted(graph):
        if state.get(node) is None:
            visit(node, [node])
    return found


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--graph", action="store_true", help="print every folder edge")
    args = parser.parse_args()
    folders = library_folders()
    problems = []
    for folder in folders:
        if layer_of(folder) is None:
            problems.append(f"{folder}: a library folder with no layer in {__file__}'s LAYERS")
    found = edges(folders, header_owners(folders))
    for (a, b), (path, line) in sorted(found.items()):
        if args.graph:
            print(f"{a} -> {b}  ({path}:{line})")
        la, lb = layer_of(a), layer_of(b)
        if la is not None and lb is not None and lb > la:
            problems.append(f"{path}:{line}: {a} (layer {la}) includes {b} (layer {lb}), a higher one")
    for cycle in cycles(found):
        problems.append("folders include each other in a circle: " + " -> ".join(cycle))
    for p in problems:
        print(p)
    print(f"{len(folders)} library folders, {len(found)} folder edges, {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
