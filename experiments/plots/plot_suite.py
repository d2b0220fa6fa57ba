#!/usr/bin/python3
"""Figures of the peglab experiment suite (issue 5) from the CSVs `peglab suite` exports.

    /usr/bin/python3 experiments/plots/plot_suite.py --csv DIR/csv --figures DIR/figures

Reads whichever of these exist in --csv (see experiments/plots/README.md for the schemas):
    filmstrip.csv + geometry.csv  -> fig1_filmstrip.png
    landscape.csv + arrows.csv    -> fig2_fd.png, fig3_reinforce.png, fig4_pi2.png
      (+ probes.csv: indeterminate points marked)
    learning_iterations.csv       -> fig5_<group>.png for each learning group
    transfer.csv                  -> transfer.png (and transfer_reference.png)
    refinement.csv                -> refinement.png
    robustness.csv, stability.csv -> robustness.png, stability.png
    sensitivity.csv               -> sensitivity.png
    dimensions.csv                -> dimensions.png
A figure whose CSV is missing or empty is skipped with one line saying so. Every PNG
written is printed as its path. Exit status: 0 on success, 1 if a CSV is malformed (the
message names file, line and column; the other figures are still drawn), 2 on bad usage.

Needs only matplotlib (Agg backend) and numpy, as packaged by Debian (python3-matplotlib).
"""

import argparse
import csv
import glob
import math
import os
import sys
import textwrap
import warnings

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
    sys.exit(f"plot_suite: {e} (interpreter {sys.executable}): this script needs matplotlib "
             "and numpy; on Debian: apt-get install python3-matplotlib, and run it with "
             "/usr/bin/python3")

# ---------------------------------------------------------------------------------------
# Conventions shared by every figure
# ---------------------------------------------------------------------------------------

DPI = 120  # readable on screen and in report.md without huge files
ENGINE_ORDER = ["box2d", "bullet", "mujoco"]  # panels left to right; unknown names after
LEARNER_ORDER = ["fd", "reinforce", "pi2", "pibb", "cem", "cmaes"]
LEARNER_LABEL = {"fd": "FD", "reinforce": "REINFORCE", "pi2": "PI²", "pibb": "PI^BB", "cem": "CEM",
                 "cmaes": "CMA-ES"}
# one colour per learner in every figure (matplotlib's default cycle, colour-blind safe-ish)
LEARNER_COLOUR = {"fd": "tab:blue", "reinforce": "tab:orange", "pi2": "tab:green", "pibb": "tab:red",
                  "cem": "tab:purple", "cmaes": "tab:brown"}
POLICY_LABEL = {"dmp": "DMP", "linear_gaussian": "linear Gaussian"}
ARROW_SETTINGS = ("rollouts", "exploration_variance")  # optional arrows.csv columns, titled
ARROW_FRACTION = 0.7  # drawn arrow length per arrow-grid spacing: long enough to read
# on a dense grid, short enough that an arrow never reaches the next root
LOG_DECADES_LANDSCAPE = 2.0  # colour the value function by log10(cost) above this span
LOG_DECADES_CURVES = 1.0  # log y-axis for learning curves above this span
PANEL_WIDTH = 4.6  # inches per engine panel of the learning curves
CHARS_PER_INCH = 9  # characters of a 12 pt title per inch of figure width, for wrapping
LINE_INCHES = 0.24  # height of one line of 11-12 pt title text
BAD_COLOUR = "0.55"  # grey: a grid point whose rollout has no finite cost
CMAP = plt.get_cmap("viridis").with_extremes(bad=BAD_COLOUR)  # the value function
THETA_Y_LABEL = r"$\theta_y$ (forcing weight on y)"
THETA_T_LABEL = r"$\theta_\theta$ (forcing weight on $\theta$)"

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


def save(fig, figures_dir, name):
    """Write fig as figures_dir/name, close it, and return the path."""
    path = os.path.join(figures_dir, name)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


# ---------------------------------------------------------------------------------------
# Figure 1: filmstrip of a successful insertion
# ---------------------------------------------------------------------------------------


def rectangle_corners(cx, cy, hw, hh, angle):
    """The 4 corners of a box of half sizes (hw, hh) at (cx, cy) rotated by angle [rad]."""
    c, s = math.cos(angle), math.sin(angle)
    local = [(-hw, -hh), (hw, -hh), (hw, hh), (-hw, hh)]
    return [(cx + c * x - s * y, cy + s * x + c * y) for x, y in local]


def truncated(cmap, lo, hi):
    """The part [lo, hi] of a colormap, so a colour bar shows only the shades drawn."""
    return LinearSegmentedColormap.from_list(f"{cmap.name}_{lo}_{hi}",
                                             cmap(np.linspace(lo, hi, 256)))


def fig_filmstrip(csv_dir, figures_dir):
    """Fig. 1: per engine, the slot walls and floor (grey) and the peg outline at each
    listed step of a successful insertion, light (early) to dark (final)."""
    poses = read_csv(os.path.join(csv_dir, "filmstrip.csv"), numeric=("step", "x", "y", "theta"),
                     text=("backend",))
    poses = [p for p in poses or [] if all(map(math.isfinite, (p["x"], p["y"], p["theta"])))]
    if not poses:
        raise Skip("filmstrip.csv missing or empty (or no finite pose)")
    geometry = read_csv(os.path.join(csv_dir, "geometry.csv"),
                        numeric=("cx", "cy", "half_width", "half_height", "angle"),
                        text=("name",))
    if geometry is None:
        raise Skip("geometry.csv missing or empty (needed for the slot and the peg's size)")
    pegs = [g for g in geometry if g["name"] == "peg"]
    if not pegs:
        raise CsvError(f"{os.path.join(csv_dir, 'geometry.csv')}: no row with name=peg")
    peg_hw, peg_hh = pegs[0]["half_width"], pegs[0]["half_height"]
    fixed = [g for g in geometry if g["name"] != "peg"]
    engines = engines_of(poses)

    # one shade per step over all engines, so a step has the same shade in every panel
    steps = [p["step"] for p in poses]
    step_norm = Normalize(vmin=min(min(steps), max(steps) - 1), vmax=max(steps))  # 1 pose: dark
    shades = truncated(plt.get_cmap("Blues"), 0.3, 1.0)  # the lightest blues are invisible

    # crop: every peg corner and the slot floor plus a margin; the walls are wide, so show
    # them only out to |x| = 4 m unless the peg goes further
    margin = 0.5  # [m]
    corners = [c for p in poses
               for c in rectangle_corners(p["x"], p["y"], peg_hw, peg_hh, p["theta"])]
    floor_bottom = min((g["cy"] - g["half_height"] for g in fixed if g["name"] == "slot_floor"),
                       default=min(y for _, y in corners))
    half_x = max(4.0, max(abs(x) for x, _ in corners) + margin)
    ylim = (min(floor_bottom, min(y for _, y in corners)) - margin,
            max(y for _, y in corners) + margin)
    ax_w = 3.4  # inches per panel: three tall panels side by side
    ax_h = min(ax_w * (ylim[1] - ylim[0]) / (2 * half_x), 8.0)  # equal aspect, capped

    fig, axes, cax = fixed_panels(
        len(engines), ax_w, ax_h, panel_title_lines=1, bottom=0.6, colorbar=True,
        title="Fig. 1: a successful noise-free insertion on each engine (peg outlines; grey: "
              "slot walls and floor; +: final centre of the peg)")
    for ax, engine in zip(axes, engines):
        for g in fixed:
            ax.add_patch(Polygon(rectangle_corners(g["cx"], g["cy"], g["half_width"],
                                                   g["half_height"], g["angle"]),
                                 closed=True, facecolor="0.7", edgecolor="0.35",
                                 linewidth=1.0, zorder=1))
        mine = sorted((p for p in poses if p["backend"] == engine), key=lambda p: p["step"])
        for p in mine:
            colour = shades(step_norm(p["step"]))
            ax.add_patch(Polygon(rectangle_corners(p["x"], p["y"], peg_hw, peg_hh, p["theta"]),
                                 closed=True, facecolor=(*colour[:3], 0.12), edgecolor=colour,
                                 linewidth=1.6, zorder=2))
        last = mine[-1]
        ax.plot(last["x"], last["y"], marker="+", color="black", markersize=9, zorder=3)
        ax.set_title(f"{engine}: {len(mine)} pose{'s' if len(mine) != 1 else ''}, steps "
                     f"{int(mine[0]['step'])}-{int(last['step'])}")
        ax.set_xlim(-half_x, half_x)
        ax.set_ylim(*ylim)
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlabel("x (m)")
        ax.set_axisbelow(True)  # the grid behind the walls
        ax.grid(True, color="0.9", linewidth=0.6)
    axes[0].set_ylabel("y (m)")
    bar = fig.colorbar(ScalarMappable(norm=step_norm, cmap=shades), cax=cax)
    bar.set_label("control step of the drawn pose")
    return save(fig, figures_dir, "fig1_filmstrip.png")


# ---------------------------------------------------------------------------------------
# Figures 2-4: value function and learner steps
# ---------------------------------------------------------------------------------------


def to_grid(xs, ys, values):
    """Scattered samples on a regular grid -> (x centres, y centres, Z[y, x]), nan where a
    grid point has no sample."""
    xs = np.round(np.asarray(xs, dtype=float), 9)  # rounding: 0.1 + 0.2 vs 0.3
    ys = np.round(np.asarray(ys, dtype=float), 9)
    xu, yu = np.unique(xs), np.unique(ys)
    z = np.full((len(yu), len(xu)), np.nan)
    z[np.searchsorted(yu, ys), np.searchsorted(xu, xs)] = values
    return xu, yu, z


def cell_edges(centres):
    """Cell boundaries around sorted cell centres (midpoints; half a step beyond the ends)."""
    c = np.asarray(centres, dtype=float)
    if len(c) == 1:
        return np.array([c[0] - 0.5, c[0] + 0.5])  # a single cell: unit width, arbitrary
    mid = 0.5 * (c[1:] + c[:-1])
    return np.concatenate([[2 * c[0] - mid[0]], mid, [2 * c[-1] - mid[-1]]])


def spacing(values):
    """The smallest gap between distinct values (the grid step), or None for one value."""
    u = np.unique(np.round(np.asarray(values, dtype=float), 9))
    return float(np.min(np.diff(u))) if len(u) > 1 else None


def outline_cells(ax, xe, ye, mask, **style):
    """Draw the boundary of the union of the True cells of mask[y, x] (cell edges xe, ye);
    works for any shape, including a single row of cells or isolated cells."""
    ny, nx = mask.shape
    inside = np.zeros((ny + 2, nx + 2), dtype=bool)  # padded: outside the grid is False
    inside[1:-1, 1:-1] = mask
    segments = []
    for j, i in zip(*np.nonzero(mask)):
        if not inside[j + 1, i]:  # left neighbour not in the region
            segments.append([(xe[i], ye[j]), (xe[i], ye[j + 1])])
        if not inside[j + 1, i + 2]:  # right
            segments.append([(xe[i + 1], ye[j]), (xe[i + 1], ye[j + 1])])
        if not inside[j, i + 1]:  # below
            segments.append([(xe[i], ye[j]), (xe[i + 1], ye[j])])
        if not inside[j + 2, i + 1]:  # above
            segments.append([(xe[i], ye[j + 1]), (xe[i + 1], ye[j + 1])])
    ax.add_collection(LineCollection(segments, **style))


def landscape_scale(costs):
    """One colour scale for all engines' cost grids: (transform, Normalize, bar label);
    log10 of the cost when the finite costs span more than LOG_DECADES_LANDSCAPE decades."""
    finite = np.concatenate([c[np.isfinite(c)] for c in costs] + [np.array([])])
    if finite.size == 0:
        return (lambda z: z), Normalize(0, 1), "noise-free cost (eq. 16-17): none finite"
    lo, hi = float(finite.min()), float(finite.max())
    if lo > 0 and math.log10(hi / lo) > LOG_DECADES_LANDSCAPE:
        return (np.log10, Normalize(math.log10(lo), math.log10(hi)),
                r"$\log_{10}$ of the noise-free cost (eq. 16-17)")
    return (lambda z: z), Normalize(lo, hi if hi > lo else lo + 1), "noise-free cost (eq. 16-17)"


def read_landscapes(csv_dir, role="production"):
    """landscape.csv as {engine: (θ_y centres, θ_θ centres, cost[θ_θ, θ_y], success mask)}
    at one step role; None if missing. Non-finite costs (diverged rollouts) become nan."""
    path = os.path.join(csv_dir, "landscape.csv")
    roles = ("role",) if "role" in header_of(path) else ()
    rows = of_role(read_csv(path, numeric=("theta_y", "theta_theta", "cost"),
                            boolean=("success",), text=("backend",) + roles), role)
    if rows is None:
        return None
    grids = {}
    for e in engines_of(rows):
        pts = [r for r in rows if r["backend"] == e]
        ty, tt = [p["theta_y"] for p in pts], [p["theta_theta"] for p in pts]
        xu, yu, cost = to_grid(ty, tt, [p["cost"] for p in pts])
        _, _, ok = to_grid(ty, tt, [1.0 if p["success"] else 0.0 for p in pts])
        cost[~np.isfinite(cost)] = np.nan
        grids[e] = (xu, yu, cost, ok == 1.0)
    return grids


def refinement_marks(csv_dir, grids):
    """({engine: (xs, ys)} of the points whose outcome at the reference step differs from
    the drawn (experiment-step) one, {engine: (xs, ys)} of the indeterminate points in
    probes.csv); empty without a refinement study."""
    changed, indeterminate = {}, {}
    reference = read_landscapes(csv_dir, "reference") if "role" in header_of(
        os.path.join(csv_dir, "landscape.csv")) else None
    for engine, (xu, yu, _, ok) in grids.items():
        if not reference or engine not in reference:
            continue
        rx, ry, _, rok = reference[engine]
        if len(rx) != len(xu) or len(ry) != len(yu):
            continue
        j, i = np.nonzero(rok != ok)
        changed[engine] = (list(xu[i]), list(yu[j]))
    probes = read_csv(os.path.join(csv_dir, "probes.csv"), numeric=("theta_y", "theta_theta"),
                      boolean=("indeterminate",), text=("backend",))
    for p in probes or []:
        if p["indeterminate"]:
            xs, ys = indeterminate.setdefault(p["backend"], ([], []))
            xs.append(p["theta_y"])
            ys.append(p["theta_theta"])
    return changed, indeterminate


def fig_value_arrows(csv_dir, figures_dir, learner, number, what):
    """Figs. 2-4: per engine, the noise-free value function over (θ_y, θ_θ) as a colour map,
    its minimum grid point (white dot), the success region (red outline) and the step the
    learner would take at each arrow root, drawn at a fixed length (direction only)."""
    name = f"fig{number}_{learner}.png"
    grids = read_landscapes(csv_dir)
    arrows = read_csv(os.path.join(csv_dir, "arrows.csv"),
                      numeric=("theta_y", "theta_theta", "step_y", "step_theta"),
                      text=("backend", "learner"), optional=ARROW_SETTINGS)
    arrows = [a for a in arrows or [] if a["learner"] == learner]
    if grids is None and not arrows:
        raise Skip(f"landscape.csv missing or empty and no {learner} rows in arrows.csv")
    if not arrows:
        print(f"note: {name}: no {learner} rows in arrows.csv (or no arrows.csv); drawing the "
              "value function without arrows")
    grids = grids or {}
    changed, indeterminate = refinement_marks(csv_dir, grids)
    engines = ordered(list(grids) + [a["backend"] for a in arrows], ENGINE_ORDER)
    transform, norm, bar_label = landscape_scale([g[2] for g in grids.values()])

    # the arrow grid's spacing per axis (the landscape's if there are no arrows); the panel
    # aspect makes one such cell square on screen, so normalised arrows look equally long
    points = [(a["theta_y"], a["theta_theta"]) for a in arrows] or \
        [(x, y) for xu, yu, _, _ in grids.values() for x in xu for y in yu]
    sx = spacing([p[0] for p in points])
    sy = spacing([p[1] for p in points])
    sx = sx or sy or 1.0  # a single root: any spacing will do
    sy = sy or sx
    # limits: the landscape's cells, and the arrow roots with room for a whole arrow
    reach = ARROW_FRACTION + 0.1 if arrows else 0.5  # in cells; 0.1 for the arrow head
    xlo = min(p[0] for p in points) - reach * sx
    xhi = max(p[0] for p in points) + reach * sx
    ylo = min(p[1] for p in points) - reach * sy
    yhi = max(p[1] for p in points) + reach * sy
    for xu, yu, _, _ in grids.values():
        xe, ye = cell_edges(xu), cell_edges(yu)
        xlo, xhi = min(xlo, xe[0]), max(xhi, xe[-1])
        ylo, yhi = min(ylo, ye[0]), max(yhi, ye[-1])
    ax_w = 4.2  # inches per panel
    ax_h = ax_w * ((yhi - ylo) / sy) / ((xhi - xlo) / sx)
    ax_h = min(max(ax_h, 1.5), 7.0)  # a very flat or tall grid: the axes box shrinks instead

    fig, axes, cax = fixed_panels(
        len(engines), ax_w, ax_h, panel_title_lines=2, bottom=1.1, colorbar=bool(grids),
        title=f"Fig. {number}: {what} steps{arrow_settings(arrows)} over the noise-free value "
              f"function; every arrow is drawn at {ARROW_FRACTION:g} of the arrow spacing "
              "(direction only: raw sizes vary by orders of magnitude)" if arrows else
              f"Fig. {number}: the noise-free value function (no {what} steps in the data)")
    image = None
    seen = set()  # which legend entries apply
    for ax, engine in zip(axes, engines):
        subtitle = "no landscape"
        if engine in grids:
            xu, yu, cost, ok = grids[engine]
            xe, ye = cell_edges(xu), cell_edges(yu)
            image = ax.pcolormesh(xe, ye, np.ma.masked_invalid(transform(cost)), cmap=CMAP,
                                  norm=norm, shading="flat", zorder=1)
            if np.isnan(cost).any():
                seen.add("nan")
            if ok.any():
                seen.add("success")
                # above the arrows: the region matters more than an arrow's tail
                outline_cells(ax, xe, ye, ok, colors="red", linewidths=1.8, zorder=4.5)
            if np.isfinite(cost).any():
                j, i = np.unravel_index(np.nanargmin(cost), cost.shape)
                ax.plot(xu[i], yu[j], "o", color="white", markeredgecolor="black",
                        markersize=9, zorder=5)
                # + 0.0 turns a -0 grid coordinate into 0
                subtitle = (f"minimum {np.nanmin(cost):.3g} at "
                            f"({xu[i] + 0.0:.3g}, {yu[j] + 0.0:.3g})")
        if engine in changed:
            # the outcome at the reference step differs from the one drawn
            cx, cy = changed[engine]
            if cx:
                ax.plot(cx, cy, "o", markerfacecolor="none", markeredgecolor="orange",
                        markersize=7, markeredgewidth=1.2, zorder=5.5)
                seen.add("changed")
        if engine in indeterminate:
            ix, iy = indeterminate[engine]
            if ix:
                ax.plot(ix, iy, "x", color="magenta", markersize=8, markeredgewidth=2, zorder=6)
                seen.add("indeterminate")
        mine = [a for a in arrows if a["backend"] == engine]
        if mine:
            seen |= draw_arrows(ax, mine, sx, sy, cell_in=ax_w * sx / (xhi - xlo))
        elif arrows:
            subtitle += "; no arrows"
        ax.set_title(f"{what if arrows else 'value function'} on {engine}\n{subtitle}")
        ax.set_xlim(xlo, xhi)
        ax.set_ylim(ylo, yhi)
        ax.set_aspect(sx / sy, adjustable="box")
        ax.set_xlabel(THETA_Y_LABEL)
    axes[0].set_ylabel(THETA_T_LABEL)
    if image is not None:
        fig.colorbar(image, cax=cax).set_label(bar_label)

    legend = [Line2D([], [], marker="o", linestyle="", color="white", markeredgecolor="black",
                     markersize=9, label="minimum of the grid")]
    if "success" in seen:
        legend.append(Line2D([], [], color="red", linewidth=1.8,
                             label="success region (the noise-free rollout inserts)"))
    if "arrow" in seen:
        legend.append(Line2D([], [], marker=r"$\rightarrow$", linestyle="", markersize=18,
                             markerfacecolor="white", markeredgecolor="black",
                             markeredgewidth=0.6, label=f"{what} step"))
    if "zero" in seen:
        legend.append(Line2D([], [], marker="o", linestyle="", color="black", markersize=4,
                             label="zero step"))
    if "bad" in seen:
        legend.append(Line2D([], [], marker="x", linestyle="", color="red", markersize=8,
                             label="non-finite step"))
    if "nan" in seen:
        legend.append(Rectangle((0, 0), 1, 1, facecolor=BAD_COLOUR,
                                label="no finite cost"))
    if "changed" in seen:
        legend.append(Line2D([], [], marker="o", linestyle="", markerfacecolor="none",
                             markeredgecolor="orange", markersize=7, markeredgewidth=1.2,
                             label="outcome differs at the finer reference step"))
    if "indeterminate" in seen:
        legend.append(Line2D([], [], marker="x", linestyle="", color="magenta", markersize=8,
                             markeredgewidth=2,
                             label="indeterminate: tiny start perturbations change the outcome"))
    fig.legend(handles=legend, loc="lower center", ncol=min(len(legend), 3), frameon=False,
               bbox_to_anchor=(0.5, 0.0))
    return save(fig, figures_dir, name)


def arrow_settings(arrows):
    """' (30 rollouts each, exploration variance 0.01)' from the optional arrows.csv columns
    rollouts and exploration_variance, when present and the same for every arrow."""
    said = []
    for column, text in zip(ARROW_SETTINGS, ("{:g} rollouts each", "exploration variance {:g}")):
        values = {a[column] for a in arrows if column in a and math.isfinite(a[column])}
        if len(values) == 1:
            said.append(text.format(values.pop()))
        elif values:
            said.append(text.format(min(values)) + f" to {max(values):g}")
    return f" ({', '.join(said)})" if said else ""


def draw_arrows(ax, rows, sx, sy, cell_in):
    """Quiver of the steps in rows, each scaled to ARROW_FRACTION of a grid cell (sx, sy;
    cell_in inches wide on screen); zero steps as black dots, non-finite ones as red
    crosses. Returns the kinds drawn."""
    x = np.array([r["theta_y"] for r in rows])
    y = np.array([r["theta_theta"] for r in rows])
    u = np.array([r["step_y"] for r in rows]) / sx  # in cells, so the length is on screen
    v = np.array([r["step_theta"] for r in rows]) / sy
    finite = np.isfinite(u) & np.isfinite(v)
    length = np.hypot(np.where(finite, u, 0.0), np.where(finite, v, 0.0))
    moving = finite & (length > 0)
    still = finite & (length == 0)
    scale = ARROW_FRACTION / np.where(moving, length, 1.0)
    kinds = set()
    if moving.any():
        kinds.add("arrow")
        # shaft width in inches: 7 % of the arrow's length, within what stays visible
        # and does not swamp a small panel
        width = min(max(0.07 * ARROW_FRACTION * cell_in, 0.018), 0.04)
        ax.quiver(x[moving], y[moving], (u * scale * sx)[moving], (v * scale * sy)[moving],
                  angles="xy", scale_units="xy", scale=1, units="inches", width=width,
                  headwidth=3, headlength=3.5, headaxislength=3, color="white",
                  edgecolor="black", linewidth=0.6, zorder=4)
    if still.any():
        kinds.add("zero")
        ax.plot(x[still], y[still], "o", color="black", markersize=4, zorder=4)
    if (~finite).any():
        kinds.add("bad")
        ax.plot(x[~finite], y[~finite], "x", color="red", markersize=8, mew=2, zorder=4)
    return kinds


# ---------------------------------------------------------------------------------------
# Figure 5: learning curves
# ---------------------------------------------------------------------------------------


def learning_runs(rows):
    """Group one learning group's iteration rows by (backend, learner, seed) into sorted
    (rollouts, cost) arrays, whether the run learned (some noise-free rollout succeeded)
    and the rollouts at its first success (None if it never learned)."""
    runs = {}
    for r in rows:
        runs.setdefault((r["backend"], r["learner"], r["seed"]), []).append(r)
    out = {}
    for key, its in runs.items():
        its.sort(key=lambda r: r["iteration"])
        first = next((r["rollouts"] for r in its if r["success"]), None)
        out[key] = (np.array([r["rollouts"] for r in its]),
                    np.array([r["noise_free_cost"] for r in its]),
                    first is not None, first)
    return out


def curve_quantiles(runs):
    """Median and quartiles over seeds of the cost against rollouts (step functions: the
    cost holds until the next iteration). A run that learned is carried forward at its final
    cost; a run that stopped unlearned counts only up to its last rollout."""
    grid = np.unique(np.concatenate([r[0] for r in runs]))
    table = np.full((len(runs), len(grid)), np.nan)
    for k, (rollouts, cost, learned, _) in enumerate(runs):
        idx = np.searchsorted(rollouts, grid, side="right") - 1  # last iteration <= grid
        valid = idx >= 0
        if not learned:
            valid &= grid <= rollouts[-1]
        table[k, valid] = cost[idx[valid]]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-nan columns: nan, not drawn
        q25, q50, q75 = np.nanpercentile(table, [25, 50, 75], axis=0)
    return grid, q25, q50, q75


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


def learning_groups(csv_dir):
    """The suite's learning groups (name, policy), in the order of learning_iterations.csv;
    [] when it is missing or empty."""
    rows = read_csv(os.path.join(csv_dir, "learning_iterations.csv"), text=("group", "policy"))
    groups = []
    for r in rows or []:
        if (r["group"], r["policy"]) not in groups:
            groups.append((r["group"], r["policy"]))
    return groups


def fig_learning(csv_dir, figures_dir, group, name):
    """Fig. 5: per engine, noise-free cost against rollouts of each learner of one learning
    group: median over seeds and interquartile band; a dotted line at the median rollouts
    to first success of a learner when at least half of its seeds learned."""
    rows = read_csv(os.path.join(csv_dir, "learning_iterations.csv"),
                    numeric=("seed", "iteration", "rollouts", "noise_free_cost"),
                    boolean=("success",), text=("group", "backend", "policy", "learner"))
    if rows is None:
        raise Skip("learning_iterations.csv missing or empty")
    rows = [r for r in rows if r["group"] == group]
    if not rows:
        raise Skip(f"no rows of group {group} in learning_iterations.csv")
    policy = rows[0]["policy"]
    fig_label = {"dmp": " left", "linear_gaussian": " right"}.get(policy, "")
    runs = learning_runs(rows)
    engines = engines_of(rows)
    learners = ordered([r["learner"] for r in rows], LEARNER_ORDER)

    curves = {}  # (engine, learner) -> (grid, q25, q50, q75, n seeds, n learned, median)
    for e in engines:
        for lr in learners:
            mine = [v for (be, le, _), v in sorted(runs.items()) if be == e and le == lr]
            if not mine:
                continue
            learned_at = [first for _, _, ok, first in mine if ok]  # at the first success
            median = float(np.median(learned_at)) if 2 * len(learned_at) >= len(mine) else None
            curves[(e, lr)] = (*curve_quantiles(mine), len(mine), len(learned_at), median)

    values = np.concatenate([np.concatenate(c[1:4]) for c in curves.values()])
    values = values[np.isfinite(values)]
    log_y = values.size > 0 and values.min() > 0 and \
        math.log10(values.max() / values.min()) > LOG_DECADES_CURVES

    policy_name = POLICY_LABEL.get(policy, policy)
    fig, axes = plt.subplots(1, len(engines), figsize=(PANEL_WIDTH * len(engines), 5.0),
                             squeeze=False, sharex=True, sharey=True, layout="constrained")
    axes = list(axes[0])
    for ax, e in zip(axes, engines):
        for lr in learners:
            if (e, lr) not in curves:
                continue
            grid, q25, q50, q75, n, n_learned, median = curves[(e, lr)]
            colour = LEARNER_COLOUR.get(lr, "tab:gray")
            label = f"{LEARNER_LABEL.get(lr, lr)}: {n_learned}/{n} seeds learned"
            if median is not None:
                label += f", median {median:.0f} rollouts"
                ax.axvline(median, color=colour, linestyle=":", linewidth=2.0, zorder=3)
            ax.fill_between(grid, q25, q75, step="post", color=colour, alpha=0.22, linewidth=0)
            ax.plot(grid, q50, drawstyle="steps-post", color=colour, linewidth=1.8, label=label)
        ax.set_title(f"{policy_name} on {e}")
        ax.set_xlabel("rollouts")
        if log_y:
            ax.set_yscale("log")
            log_ticks(ax)
        ax.grid(True, which="major", color="0.88", linewidth=0.6)
        ax.set_xlim(left=0)
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), frameon=False)
    axes[0].set_ylabel("noise-free cost" + (" (log scale)" if log_y else ""))
    title = (f"Fig. 5{fig_label}: learning with the {policy_name} policy (group {group}). "
             "Line: median over "
             "seeds; band: interquartile range; runs that learned the task are carried forward "
             "at their final cost; dotted line: median rollouts to success of the runs that "
             "learned (drawn if at least half the seeds learned)")
    width_in = fig.get_size_inches()[0]
    fig.suptitle(textwrap.fill(title, width=max(40, int(CHARS_PER_INCH * width_in))))
    return save(fig, figures_dir, name)


# ---------------------------------------------------------------------------------------
# Transfer matrix
# ---------------------------------------------------------------------------------------


def fig_transfer(csv_dir, figures_dir, role="production"):
    """Transfer: for each (learning group, learner), the success rate of the policies
    learned on a source engine (rows) when evaluated noise-free on a target engine
    (columns), at the group's own physics step or at the refinement's reference step."""
    path = os.path.join(csv_dir, "transfer.csv")
    roles = ("role",) if "role" in header_of(path) else ()
    rows = of_role(read_csv(path, boolean=("success",),
                            text=("group", "source_backend", "target_backend", "policy",
                                  "learner") + roles), role)
    if rows is None:
        raise Skip(f"transfer.csv missing or without {role} rows")
    groups = []
    for r in rows:
        if r["group"] not in groups:
            groups.append(r["group"])
    learners = ordered([r["learner"] for r in rows], LEARNER_ORDER)
    combos = [(g, lr) for g in groups for lr in learners
              if any(r["group"] == g and r["learner"] == lr for r in rows)]
    sources = ordered([r["source_backend"] for r in rows], ENGINE_ORDER)
    targets = ordered([r["target_backend"] for r in rows], ENGINE_ORDER)
    ncols = min(len(combos), 3)  # panels per row: DMP's three learners fit in one
    nrows = math.ceil(len(combos) / ncols)
    cell_in = 0.85  # inches per matrix cell
    fig, grid = plt.subplots(nrows, ncols, squeeze=False, layout="constrained",
                             figsize=(cell_in * len(targets) * ncols + 1.2 * ncols + 1.2,
                                      (cell_in * len(sources) + 1.1) * nrows + 0.7))
    panels = list(grid.flat)
    for ax in panels[len(combos):]:
        ax.set_visible(False)
    norm, cmap = Normalize(0.0, 1.0), plt.get_cmap("viridis")
    for k, ((group, learner), ax) in enumerate(zip(combos, panels)):
        mine = [r for r in rows if r["group"] == group and r["learner"] == learner]
        rate = np.full((len(sources), len(targets)), np.nan)
        for i, s in enumerate(sources):
            for j, t in enumerate(targets):
                cell = [r["success"] for r in mine
                        if r["source_backend"] == s and r["target_backend"] == t]
                if cell:
                    rate[i, j] = sum(cell) / len(cell)
                    ax.text(j, i, f"{sum(cell)}/{len(cell)}", ha="center", va="center",
                            color="white" if rate[i, j] < 0.6 else "black")  # contrast
        image = ax.imshow(rate, cmap=cmap, norm=norm)
        ax.set_xticks(range(len(targets)), targets)
        ax.set_yticks(range(len(sources)), sources)
        ax.set_xlabel("evaluated on")
        if k % ncols == 0:  # only at the left: a y label would run into the panel before
            ax.set_ylabel("learned on")
        ax.set_title(f"{group}: {LEARNER_LABEL.get(learner, learner)}")
    fig.colorbar(image, ax=panels[:len(combos)], shrink=0.8).set_label(
        "success rate (noise-free)")
    at = ("at the learning step" if role == "production"
          else "at the refinement's finer reference step")
    fig.suptitle("Transfer: policies learned on one engine, evaluated without noise on "
                 f"another {at}\n(cell text: successes / policies evaluated)")
    return save(fig, figures_dir, "transfer.png" if role == "production"
                else "transfer_reference.png")


def fig_refinement(csv_dir, figures_dir):
    """Refinement: per refined point, each engine's deviation from its own finest run
    against the physics step (log-log), with a first-order slope for comparison; a hollow
    marker is a step whose outcome differs from the finest one."""
    rows = read_csv(os.path.join(csv_dir, "refinement.csv"),
                    numeric=("point", "dt", "deviation"), text=("backend", "theta", "outcome"))
    if rows is None:
        raise Skip("refinement.csv missing or empty")
    points = sorted({int(r["point"]) for r in rows})
    engines = engines_of(rows)
    ncols = min(len(points), 3)
    nrows = math.ceil(len(points) / ncols)
    fig, grid = plt.subplots(nrows, ncols, squeeze=False, layout="constrained",
                             figsize=(4.4 * ncols, 3.6 * nrows + 0.6))
    panels = list(grid.flat)
    for ax in panels[len(points):]:
        ax.set_visible(False)
    colours = {e: f"C{k}" for k, e in enumerate(engines)}
    for ax, point in zip(panels, points):
        mine = [r for r in rows if int(r["point"]) == point]
        theta = mine[0]["theta"].replace(";", ", ")
        for e in engines:
            ladder = sorted((r for r in mine if r["backend"] == e), key=lambda r: -r["dt"])
            if not ladder:
                continue
            finest = ladder[-1]["outcome"]
            pts = [(r["dt"], r["deviation"], r["outcome"] == finest) for r in ladder[:-1]
                   if math.isfinite(r["deviation"]) and r["deviation"] > 0]
            if not pts:
                continue
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "-", color=colours[e], label=e)
            for dt, dev, same in pts:
                ax.plot(dt, dev, "o", color=colours[e],
                        markerfacecolor=colours[e] if same else "none")
        dts = sorted({r["dt"] for r in mine})
        devs = [r["deviation"] for r in mine if math.isfinite(r["deviation"]) and r["deviation"] > 0]
        if len(dts) > 1 and devs:
            top = max(devs)
            ax.plot([dts[-1], dts[1]], [top, top * dts[1] / dts[-1]], ":", color="0.4",
                    label="first order")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("physics step dt [s]")
        ax.set_ylabel("largest deviation from the finest run")
        ax.set_title(f"θ = ({theta})")
        ax.legend(fontsize=8)
    fig.suptitle("Refinement: each engine against its own finest physics step "
                 "(hollow: the outcome differs from the finest)")
    return save(fig, figures_dir, "refinement.png")


# ---------------------------------------------------------------------------------------


# ---------------------------------------------------------------------------------------
# Robustness (seed section 6): success against push magnitude, DMP against linear policy
# ---------------------------------------------------------------------------------------


def wilson(k, n, z=1.96):
    """Wilson score interval of k successes in n trials (as peglab's wilson_interval)."""
    if n <= 0:
        return 0.0, 1.0
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return max(0.0, centre - half), min(1.0, centre + half)


def fig_robustness(csv_dir, figures_dir, study="robustness"):
    """Success against disturbance magnitude of the learned DMP and linear policies: the
    study [robustness] (pushes) or [stability] (execution noise)."""
    rows = read_csv(os.path.join(csv_dir, f"{study}.csv"),
                    numeric=("magnitude", "samples", "successes"), text=("backend", "policy"),
                    optional=("seed", "same_policy_as"))
    if rows is None:
        raise Skip(f"no csv/{study}.csv (the suite has no [{study}], or nothing learned)")
    # a repeat of a bit-identical learned policy (FD's seeds) counts once, as in the report
    rows = [r for r in rows if r.get("same_policy_as", r.get("seed")) == r.get("seed")]
    engines = engines_of(rows)
    fig, axes = plt.subplots(1, len(engines), figsize=(4.2 * len(engines), 3.6), sharey=True,
                             squeeze=False, constrained_layout=True)
    fig.suptitle(("Success under execution noise" if study == "stability" else
                  "Success under outside forces") +
                 ", pooled over distinct learned policies (Wilson 95% intervals)")
    for ax, engine in zip(axes[0], engines):
        for policy, style in (("dmp", "o-"), ("linear_gaussian", "s--")):
            sums = {}
            for r in rows:
                if r["backend"] == engine and r["policy"] == policy:
                    k, n = sums.get(r["magnitude"], (0, 0))
                    sums[r["magnitude"]] = (k + r["successes"], n + r["samples"])
            if not sums:
                continue
            ms = sorted(sums)
            rate = [sums[m][0] / sums[m][1] for m in ms]
            lo = [wilson(*sums[m])[0] for m in ms]
            hi = [wilson(*sums[m])[1] for m in ms]
            ax.fill_between(ms, lo, hi, alpha=0.2)
            ax.plot(ms, rate, style, label=policy)
        ax.set_title(engine)
        ax.set_xlabel("magnitude (impulse m/s, force N, or noise σ N)")
        ax.axhline(0.5, color="0.6", linewidth=0.8)
        ax.set_ylim(-0.02, 1.02)
        ax.grid(True, color="0.9", linewidth=0.6)
        ax.legend(loc="lower left")
    axes[0][0].set_ylabel("success rate")
    return save(fig, figures_dir, f"{study}.png")


def append_learned_fraction(runs, rate, lo, hi):
    """Appends the fraction of runs that learned, and its distances to the Wilson 95%
    bounds below and above (errorbar's yerr), to the three lists."""
    k, n = sum(r["learned"] for r in runs), len(runs)
    low, high = wilson(k, n)
    rate.append(k / n)
    lo.append(k / n - low)
    hi.append(high - k / n)


def fig_sensitivity(csv_dir, figures_dir):
    """Learned fraction per initial theta (seed section 6), one panel per engine, one line
    per group and learner, with Wilson 95% intervals."""
    rows = read_csv(os.path.join(csv_dir, "sensitivity.csv"), numeric=("point", "learned"),
                    text=("group", "backend", "learner", "theta0"))
    if rows is None:
        raise Skip("no csv/sensitivity.csv (the suite has no [sensitivity])")
    engines = engines_of(rows)
    points = sorted({r["point"] for r in rows})
    labels = {r["point"]: "(" + r["theta0"].replace(";", ", ") + ")" for r in rows}
    fig, axes = plt.subplots(1, len(engines), figsize=(max(4.2, 0.9 * len(points) + 1.5) * len(engines), 3.8),
                             sharey=True, squeeze=False, constrained_layout=True)
    fig.suptitle("Runs that learned, per initial θ₀\n(Wilson 95% intervals)")
    for ax, engine in zip(axes[0], engines):
        cases = sorted({(r["group"], r["learner"]) for r in rows if r["backend"] == engine})
        width = 0.8 / max(1, len(cases))
        for c, (group, learner) in enumerate(cases):
            xs, rate, lo, hi = [], [], [], []
            for p in points:
                runs = [r for r in rows if r["backend"] == engine and r["group"] == group
                        and r["learner"] == learner and r["point"] == p]
                if not runs:
                    continue
                xs.append(p + (c - (len(cases) - 1) / 2) * width)
                append_learned_fraction(runs, rate, lo, hi)
            ax.errorbar(xs, rate, yerr=[lo, hi], fmt="o", capsize=3,
                        label=f"{learner}" if len({g for g, _ in cases}) == 1 else f"{group}, {learner}")
        ax.set_title(engine)
        ax.set_xticks(points)
        ax.set_xticklabels([labels[p] for p in points], rotation=30, ha="right", fontsize=8)
        ax.set_xlabel("initial θ₀")
        ax.axhline(0.5, color="0.6", linewidth=0.8)
        ax.set_ylim(-0.02, 1.02)
        ax.grid(True, color="0.9", linewidth=0.6)
        ax.legend(loc="best", fontsize=8)
    axes[0][0].set_ylabel("fraction of runs that learned")
    return save(fig, figures_dir, "sensitivity.png")


def fig_dimensions(csv_dir, figures_dir):
    """Learned fraction against basis functions per learned DOF (seed section 6), one panel
    per engine, one colour per learner, one line style per set of learned DOFs, with Wilson
    95% intervals."""
    rows = read_csv(os.path.join(csv_dir, "dimensions.csv"),
                    numeric=("bases", "parameters", "learned", "rollouts_to_success",
                             "iterations", "final_noise_free_cost"),
                    text=("group", "backend", "learner", "dofs"))
    if rows is None:
        raise Skip("no csv/dimensions.csv (the suite has no [dimensions])")
    engines = engines_of(rows)
    bases = sorted({r["bases"] for r in rows})
    dof_sets = sorted({r["dofs"] for r in rows}, key=lambda d: (len(d), d))
    styles = ["-", "--", ":", "-."]
    fig, axes = plt.subplots(1, len(engines), figsize=(max(6.0, 4.6 * len(engines)), 3.8),
                             sharey=True, squeeze=False, constrained_layout=True)
    fig.suptitle("Runs that learned against p, the basis functions per learned DOF\n"
                 "(Wilson 95% intervals; line style: the learned DOFs)")
    for ax, engine in zip(axes[0], engines):
        learners = ordered([r["learner"] for r in rows if r["backend"] == engine], LEARNER_ORDER)
        cases = [(lr, d) for lr in learners for d in dof_sets]
        shift = 0.06  # in log10(p): keeps the intervals of one p apart
        for c, (learner, dofs) in enumerate(cases):
            xs, rate, lo, hi = [], [], [], []
            for p in bases:
                runs = [r for r in rows if r["backend"] == engine and r["learner"] == learner
                        and r["dofs"] == dofs and r["bases"] == p]
                if not runs:
                    continue
                # runs with identical results count once, as in the report (FD's seeds
                # repeat one noise-free run)
                runs = list({(r["learned"], r["rollouts_to_success"], r["iterations"],
                              r["final_noise_free_cost"]): r for r in runs}.values())
                xs.append(p * 10 ** ((c - (len(cases) - 1) / 2) * shift / max(1, len(cases) - 1)))
                append_learned_fraction(runs, rate, lo, hi)
            if xs:
                ax.errorbar(xs, rate, yerr=[lo, hi], fmt="o", capsize=3,
                            linestyle=styles[dof_sets.index(dofs) % len(styles)],
                            color=LEARNER_COLOUR.get(learner, "tab:gray"),
                            label=f"{LEARNER_LABEL.get(learner, learner)}, {dofs.replace('+', ', ')}")
        ax.set_xscale("log")
        ax.set_xticks(bases)
        ax.set_xticklabels([str(p) for p in bases])
        ax.minorticks_off()
        ax.set_title(engine)
        ax.set_xlabel("basis functions per learned DOF, p")
        ax.axhline(0.5, color="0.6", linewidth=0.8)
        ax.set_ylim(-0.02, 1.02)
        ax.grid(True, color="0.9", linewidth=0.6)
        ax.legend(loc="best", fontsize=7)
    axes[0][0].set_ylabel("fraction of runs that learned")
    return save(fig, figures_dir, "dimensions.png")


FIGURES = [
    ("fig1_filmstrip.png", fig_filmstrip, ()),
    ("fig2_fd.png", fig_value_arrows, ("fd", 2, "FD gradient")),
    ("fig3_reinforce.png", fig_value_arrows, ("reinforce", 3, "REINFORCE gradient")),
    ("fig4_pi2.png", fig_value_arrows, ("pi2", 4, "PI² update")),
    # then one fig5_<group>.png per learning group (learning_figures below)
    ("transfer.png", fig_transfer, ()),
    ("transfer_reference.png", fig_transfer, ("reference",)),
    ("refinement.png", fig_refinement, ()),
    ("robustness.png", fig_robustness, ()),
    ("stability.png", fig_robustness, ("stability",)),
    ("sensitivity.png", fig_sensitivity, ()),
    ("dimensions.png", fig_dimensions, ()),
]


def learning_figures(csv_dir):
    """Fig. 5 for each learning group of the suite: fig5_<group>.png."""
    return [(f"fig5_{group}.png", fig_learning, (group, f"fig5_{group}.png"))
            for group, _ in learning_groups(csv_dir)]


def remove_stale(figures_dir, name):
    """Delete a PNG left by an earlier run for a figure not drawn now (a report would show
    it as current); returns what to add to the message."""
    path = os.path.join(figures_dir, name)
    if not os.path.exists(path):
        return ""
    os.remove(path)
    return f" (removed the old {path})"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter,
                                     epilog="\n\n".join(__doc__.split("\n\n")[1:]))
    parser.add_argument("--csv", required=True, help="directory with the exported CSVs")
    parser.add_argument("--figures", required=True, help="directory for the PNGs (created)")
    args = parser.parse_args(argv)
    sys.stdout.reconfigure(line_buffering=True)  # keep stdout and stderr lines in order
    if not os.path.isdir(args.csv):
        print(f"plot_suite: --csv {args.csv}: no such directory", file=sys.stderr)
        return 2
    try:
        os.makedirs(args.figures, exist_ok=True)
    except OSError as e:
        print(f"plot_suite: --figures {args.figures}: {e.strerror}", file=sys.stderr)
        return 1

    failed = 0
    try:
        figures = FIGURES[:4] + learning_figures(args.csv) + FIGURES[4:]
    except CsvError as e:
        print(f"plot_suite: fig5: {e}", file=sys.stderr)
        figures, failed = FIGURES, 1
    drawn = {name for name, _, _ in figures}
    for old in glob.glob(os.path.join(args.figures, "fig5_*.png")):
        if os.path.basename(old) not in drawn:  # a group no longer in the suite
            os.remove(old)
    for name, function, extra in figures:
        try:
            print(function(args.csv, args.figures, *extra))
        except Skip as why:
            print(f"skipped {name}: {why}{remove_stale(args.figures, name)}")
        except CsvError as e:
            print(f"plot_suite: {name}: {e}{remove_stale(args.figures, name)}", file=sys.stderr)
            failed += 1
    if failed:
        print(f"plot_suite: {failed} figure(s) not drawn because of the errors above",
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
