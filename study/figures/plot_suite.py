#!/usr/bin/python3
"""Draws a peglab suite's figures: every figure its studies declare, each by its study's
own module, from the CSVs the suite exported.

    /usr/bin/python3 plot_suite.py --csv DIR/csv --figures DIR/figures --manifest DIR/figures.toml

The manifest (written by `peglab suite`) lists each figure: its file, the study's module
(a path), the function and its arguments; the function is called as
function(csv_dir, figures_dir, *args) and returns the PNG's path. The modules share the
conventions of peglab_plots.py (beside this script), importable by them. A figure whose
data are missing is skipped with one line saying so (Skip); a PNG in --figures that no
figure of the manifest writes is removed (a report would show it as current). Every PNG
written is printed as its path. Exit status: 0 on success, 1 if a figure failed (a CSV
that cannot be used: the message names file, line and column; the other figures are still
drawn), 2 on bad usage.

Needs only matplotlib (Agg backend) and numpy, as packaged by Debian (python3-matplotlib).
"""

import argparse
import glob
import importlib.util
import os
import sys
import tomllib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # peglab_plots for the modules
from peglab_plots import CsvError, Skip  # noqa: E402


def load_module(path, cache):
    """The module at path, imported once."""
    if path not in cache:
        name = "peglab_figures_" + os.path.splitext(os.path.basename(path))[0]
        spec = importlib.util.spec_from_file_location(name, path)
        if spec is None or spec.loader is None:
            raise ImportError(f"cannot import {path}")
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        cache[path] = module
    return cache[path]


def remove_stale(figures_dir, name):
    """Delete a PNG left by an earlier run for a figure not drawn now; returns what to add
    to the message."""
    path = os.path.join(figures_dir, name)
    if not os.path.exists(path):
        return ""
    os.remove(path)
    return f" (removed the old {path})"


def draw(figure, csv_dir, figures_dir, modules):
    """Draws one manifest entry; returns 0, or 1 if it failed."""
    name = figure["file"]
    try:
        module = load_module(figure["module"], modules)
        function = getattr(module, figure["function"])
        print(function(csv_dir, figures_dir, *figure.get("args", [])))
    except Skip as why:
        print(f"skipped {name}: {why}{remove_stale(figures_dir, name)}")
    except CsvError as e:
        print(f"plot_suite: {name}: {e}{remove_stale(figures_dir, name)}", file=sys.stderr)
        return 1
    except (ImportError, AttributeError, OSError) as e:
        print(f"plot_suite: {name}: {figure['module']}: {e}", file=sys.stderr)
        return 1
    return 0


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter,
                                     epilog="\n\n".join(__doc__.split("\n\n")[1:]))
    parser.add_argument("--csv", required=True, help="directory with the exported CSVs")
    parser.add_argument("--figures", required=True, help="directory for the PNGs (created)")
    parser.add_argument("--manifest", required=True, help="figures.toml of the suite")
    args = parser.parse_args(argv)
    sys.stdout.reconfigure(line_buffering=True)  # keep stdout and stderr lines in order
    if not os.path.isdir(args.csv):
        print(f"plot_suite: --csv {args.csv}: no such directory", file=sys.stderr)
        return 2
    try:
        with open(args.manifest, "rb") as f:
            figures = tomllib.load(f).get("figure", [])
    except (OSError, tomllib.TOMLDecodeError) as e:
        print(f"plot_suite: --manifest {args.manifest}: {e}", file=sys.stderr)
        return 2
    try:
        os.makedirs(args.figures, exist_ok=True)
    except OSError as e:
        print(f"plot_suite: --figures {args.figures}: {e.strerror}", file=sys.stderr)
        return 1
    listed = {f["file"] for f in figures}
    for old in glob.glob(os.path.join(args.figures, "*.png")):
        if os.path.basename(old) not in listed:  # a figure this suite no longer has
            os.remove(old)
    modules = {}
    failed = sum(draw(f, args.csv, args.figures, modules) for f in figures)
    if failed:
        print(f"plot_suite: {failed} figure(s) not drawn because of the errors above",
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
