"""Conventions shared by every figure of a peglab suite: the look (sizes, engine and
learner order and colours), reading the suite's CSVs with clear errors, and small layout
helpers. Each study's figure module imports what it needs from here:

    from peglab_plots import read_csv, engines_of, save, Skip, CsvError, plt, np

A figure function has the signature f(csv_dir, figures_dir, *args) -> path of the PNG it
wrote; it raises Skip when its data are absent (not an error) and CsvError for a CSV it
cannot use (naming file, line and column). Statistics come computed in the CSVs (peglab's
C++ computes them once); a module draws them, it does not recompute them.
"""

import csv
import math
import os
import sys
import textwrap

try:
    import matplotlib

    matplotlib.use("Agg")  # no display: the suite runs headless
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.cm import ScalarMappable
    from matplotlib.collections import LineCollection
    from matplotlib.colors import LinearSegmentedColormap, Normalize
    from matplotlib.lines import Line2D
    from matplotlib.patches import Polygon, Rectangle
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter
except ImportError as e:
    sys.exit(f"peglab_plots: {e} (interpreter {sys.executable}): this script needs matplotlib "
             "and numpy; on Debian: apt-get install python3-matplotlib, and run it with "
             "/usr/bin/python3")


DPI = 120  # readable on screen and in report.md without huge files
ENGINE_ORDER = ["box2d", "bullet", "mujoco", "ode", "dart"]  # panels left to right; others after
LEARNER_ORDER = ["fd", "reinforce", "pi2", "pibb", "cem", "cmaes"]
LEARNER_LABEL = {"fd": "FD", "reinforce": "REINFORCE", "pi2": "PI²", "pibb": "PI^BB", "cem": "CEM",
                 "cmaes": "CMA-ES"}
# one colour per learner in every figure (matplotlib's default cycle, colour-blind safe-ish)
LEARNER_COLOUR = {"fd": "tab:blue", "reinforce": "tab:orange", "pi2": "tab:green", "pibb": "tab:red",
                  "cem": "tab:purple", "cmaes": "tab:brown"}
POLICY_LABEL = {"dmp": "DMP", "linear_gaussian": "linear Gaussian"}
CHARS_PER_INCH = 9  # characters of a 12 pt title per inch of figure width, for wrapping
LINE_INCHES = 0.24  # height of one line of 11-12 pt title text

plt.rcParams.update(
    {
        "font.size": 10,
        "axes.titlesize": 11,
        "axes.labelsize": 10,
        "legend.fontsize": 9,
        "figure.titlesize": 12,
    }
)


class CsvError(Exception):
    """A CSV that exists but cannot be used: wrong header, a value that is not a number."""


class Skip(Exception):
    """A figure that cannot be drawn from the data present (not an error)."""


# ---------------------------------------------------------------------------------------
# Reading
# ---------------------------------------------------------------------------------------


def parse_number(text):
    """A CSV number: shortest round-trip decimal, 'nan'/'inf', or empty (-> nan)."""
    text = text.strip()
    if text == "":
        return math.nan
    return float(text)  # raises ValueError on anything else


def parse_bool(text):
    """A CSV boolean: 0/1 (also true/false)."""
    t = text.strip().lower()
    if t in ("1", "true"):
        return True
    if t in ("0", "false"):
        return False
    raise ValueError(f"expected 0 or 1, got {text!r}")


def read_csv(path, numeric=(), boolean=(), text=(), optional=()):
    """Rows of a CSV as dicts with the listed columns converted (extra columns ignored);
    the numeric columns in `optional` are read when the header has them.

    Returns None when the file is missing or has no data row (the caller skips the
    figure); raises CsvError naming file, line and column for a malformed file.
    """
    if not os.path.isfile(path) or os.path.getsize(path) == 0:
        return None
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.reader(f)
        header = next(reader, None)
        if header is None:
            return None
        header = [h.strip() for h in header]
        numeric = list(numeric) + [c for c in optional if c in header]
        wanted = list(text) + list(numeric) + list(boolean)
        missing = [c for c in wanted if c not in header]
        if missing:
            raise CsvError(
                f"{path}:1: missing column(s) {', '.join(missing)} (header: {','.join(header)})"
            )
        index = {c: header.index(c) for c in wanted}
        rows = []
        for line_no, fields in enumerate(reader, start=2):
            if not fields or all(not x.strip() for x in fields):
                continue  # a trailing blank line
            if len(fields) < len(header):
                raise CsvError(f"{path}:{line_no}: {len(fields)} fields, header has {len(header)}")
            row = {}
            for c in wanted:
                raw = fields[index[c]]
                try:
                    if c in numeric:
                        row[c] = parse_number(raw)
                    elif c in boolean:
                        row[c] = parse_bool(raw)
                    else:
                        row[c] = raw.strip()
                except ValueError:
                    raise CsvError(f"{path}:{line_no}: column {c}: bad value {raw!r}") from None
            rows.append(row)
    return rows or None


def header_of(path):
    """The column names of a CSV, or [] when it is missing or empty."""
    if not os.path.isfile(path) or os.path.getsize(path) == 0:
        return []
    with open(path, newline="", encoding="utf-8") as f:
        return [h.strip() for h in next(csv.reader(f), [])]


def of_role(rows, role):
    """The rows of one step role ("production": the experiment's own physics step,
    "reference": the refinement study's finer one); all rows of a CSV without roles."""
    if rows is None or not rows or "role" not in rows[0]:
        return rows
    return [r for r in rows if r["role"] == role] or None


def ordered(names, order):
    """The distinct names, those in `order` first in that order, then the rest sorted."""
    present = set(names)
    return [n for n in order if n in present] + sorted(present - set(order))


def engines_of(rows, key="backend"):
    """The engines present in rows, in the panel order."""
    return ordered((r[key] for r in rows), ENGINE_ORDER)


def fixed_panels(n, ax_w, ax_h, title, panel_title_lines, bottom, colorbar=False):
    """A figure with n side-by-side axes of exactly ax_w x ax_h inches, sharing x and y
    (for equal-aspect plots, where constrained layout leaves large gaps), the figure title
    wrapped to its width above panel titles of panel_title_lines lines, bottom inches
    below the axes, and a colour-bar axes at the right if asked."""
    left, gap = 0.9, 0.3  # inches: y tick labels and y label; between panels
    bar_space = 1.4 if colorbar else 0.3  # gap, bar, its tick labels and its label
    fig_w = left + n * ax_w + (n - 1) * gap + bar_space
    wrapped = textwrap.fill(title, width=max(40, int(CHARS_PER_INCH * fig_w)))
    top = 0.15 + LINE_INCHES * (wrapped.count("\n") + 1) + 0.1 + LINE_INCHES * panel_title_lines
    fig_h = bottom + ax_h + top
    fig = plt.figure(figsize=(fig_w, fig_h))
    fig.suptitle(wrapped, y=1 - 0.1 / fig_h, va="top")
    axes = []
    for k in range(n):
        rect = [(left + k * (ax_w + gap)) / fig_w, bottom / fig_h, ax_w / fig_w, ax_h / fig_h]
        ax = fig.add_axes(rect, sharex=axes[0] if axes else None,
                          sharey=axes[0] if axes else None)
        if k:
            ax.tick_params(labelleft=False)
        axes.append(ax)
    cax = None
    if colorbar:
        x0 = left + n * ax_w + (n - 1) * gap + 0.25
        cax = fig.add_axes([x0 / fig_w, bottom / fig_h, 0.2 / fig_w, ax_h / fig_h])
    return fig, axes, cax


def wilson_yerr(rows):
    """errorbar's yerr for rows of a *_summary.csv: rate to its Wilson interval."""
    return [[r["rate"] - r["wilson_low"] for r in rows],
            [r["wilson_high"] - r["rate"] for r in rows]]


def rate_axes(ax):
    """A success-rate panel's y axis: 0 to 1 with the one-half line the verdicts use."""
    ax.axhline(0.5, color="0.6", linewidth=0.8)
    ax.set_ylim(-0.02, 1.02)
    ax.grid(True, color="0.9", linewidth=0.6)


def save(fig, figures_dir, name):
    """Write fig as figures_dir/name, close it, and return the path."""
    path = os.path.join(figures_dir, name)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path




def rectangle_corners(cx, cy, hw, hh, angle):
    """The 4 corners of a box of half sizes (hw, hh) at (cx, cy) rotated by angle [rad]."""
    c, s = math.cos(angle), math.sin(angle)
    local = [(-hw, -hh), (hw, -hh), (hw, hh), (-hw, hh)]
    return [(cx + c * x - s * y, cy + s * x + c * y) for x, y in local]


def truncated(cmap, lo, hi):
    """The part [lo, hi] of a colormap, so a colour bar shows only the shades drawn."""
    return LinearSegmentedColormap.from_list(f"{cmap.name}_{lo}_{hi}",
                                             cmap(np.linspace(lo, hi, 256)))


def log_ticks(ax):
    """Label a log y-axis at 1, 2 and 5 times powers of ten (a span of one or two decades
    would otherwise show a single labelled tick)."""
    ax.yaxis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    ax.yaxis.set_minor_locator(LogLocator(base=10, subs=np.arange(1.0, 10.0)))
    ax.yaxis.set_minor_formatter(NullFormatter())

    def label(value, _):
        exponent = math.floor(math.log10(value) + 1e-9)
        mantissa = round(value / 10**exponent)
        return rf"${mantissa}\times10^{{{exponent}}}$" if mantissa != 1 else rf"$10^{{{exponent}}}$"

    ax.yaxis.set_major_formatter(FuncFormatter(label))


def learner_label(name):
    """How a learner is named in figures: the built-ins' usual spelling, else its name."""
    return LEARNER_LABEL.get(name, name)


def learner_colour(name):
    """One colour per learner in every figure; a learner without one of its own (a
    plugin's) gets one of the remaining tableau colours, the same in every figure."""
    if name in LEARNER_COLOUR:
        return LEARNER_COLOUR[name]
    spare = ["tab:pink", "tab:olive", "tab:cyan", "tab:gray"]
    return spare[sum(map(ord, name)) % len(spare)]


def wrapped_title(fig, title):
    """The figure's title wrapped to its width."""
    width_in = fig.get_size_inches()[0]
    fig.suptitle(textwrap.fill(title, width=max(40, int(CHARS_PER_INCH * width_in))))
