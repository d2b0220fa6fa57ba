"""The landscape study's figures (the seed's Figs. 2-4): per engine, the noise-free value
function over the policy's two learned parameters as a colour map, its minimum grid point,
the success region, and the step an arrow learner would take at each arrow root (from
csv/landscape.csv and csv/arrows.csv; with a refinement study, the points whose outcome
changes at the reference step and the indeterminate ones from csv/probes.csv)."""

import math
import os

from peglab_plots import (ENGINE_ORDER, CsvError, LineCollection, Line2D, Normalize, Rectangle,
                          Skip, engines_of, fixed_panels, header_of, learner_label, np, of_role,
                          ordered, plt, read_csv, save)

ARROW_SETTINGS = ("rollouts", "exploration_variance")  # optional arrows.csv columns, titled
ARROW_FRACTION = 0.7  # drawn arrow length per arrow-grid spacing: long enough to read
# on a dense grid, short enough that an arrow never reaches the next root
LOG_DECADES = 2.0  # colour the value function by log10(cost) above this span
BAD_COLOUR = "0.55"  # grey: a grid point whose rollout has no finite cost
CMAP = plt.get_cmap("viridis").with_extremes(bad=BAD_COLOUR)  # the value function
THETA_Y_LABEL = r"$\theta_y$ (the first learned parameter)"
THETA_T_LABEL = r"$\theta_\theta$ (the second learned parameter)"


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
    log10 of the cost when the finite costs span more than LOG_DECADES decades."""
    finite = np.concatenate([c[np.isfinite(c)] for c in costs] + [np.array([])])
    if finite.size == 0:
        return (lambda z: z), Normalize(0, 1), "noise-free cost (eq. 16-17): none finite"
    lo, hi = float(finite.min()), float(finite.max())
    if lo > 0 and math.log10(hi / lo) > LOG_DECADES:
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


def value_and_arrows(csv_dir, figures_dir, learner):
    """Per engine, the noise-free value function over (θ_y, θ_θ) as a colour map, its
    minimum grid point (white dot), the success region (red outline) and the step the
    learner would take at each arrow root, drawn at a fixed length (direction only). An
    empty learner: the value function alone."""
    name = f"arrows_{learner}.png" if learner else "landscape.png"
    what = f"{learner_label(learner)} step" if learner else "value function"
    grids = read_landscapes(csv_dir)
    arrows = read_csv(os.path.join(csv_dir, "arrows.csv"),
                      numeric=("theta_y", "theta_theta", "step_y", "step_theta"),
                      text=("backend", "learner"), optional=ARROW_SETTINGS)
    arrows = [a for a in arrows or [] if a["learner"] == learner]
    if grids is None and not arrows:
        raise Skip(f"landscape.csv missing or empty and no {learner} rows in arrows.csv")
    grids = grids or {}
    engines = ordered(list(grids) + [a["backend"] for a in arrows], ENGINE_ORDER)
    box = panel_box(grids, arrows)
    fig, axes, cax = fixed_panels(
        len(engines), box["ax_w"], box["ax_h"], panel_title_lines=2, bottom=1.1,
        colorbar=bool(grids),
        title=f"{what}s{arrow_settings(arrows)} over the noise-free value function; every "
              f"arrow is drawn at {ARROW_FRACTION:g} of the arrow spacing (direction only: raw "
              "sizes vary by orders of magnitude)" if arrows else
              f"the noise-free value function (no {what}s in the data)")
    changed, indeterminate = refinement_marks(csv_dir, grids)
    transform, norm, bar_label = landscape_scale([g[2] for g in grids.values()])
    image, seen = None, set()  # which legend entries apply
    for ax, engine in zip(axes, engines):
        subtitle = "no landscape"
        if engine in grids:
            image, subtitle = draw_grid(ax, grids[engine], transform, norm, seen)
        seen |= draw_marks(ax, changed.get(engine), indeterminate.get(engine))
        mine = [a for a in arrows if a["backend"] == engine]
        if mine:
            seen |= draw_arrows(ax, mine, box["sx"], box["sy"],
                                cell_in=box["ax_w"] * box["sx"] / (box["xhi"] - box["xlo"]))
        elif arrows:
            subtitle += "; no arrows"
        ax.set_title(f"{what} on {engine}\n{subtitle}")
        ax.set_xlim(box["xlo"], box["xhi"])
        ax.set_ylim(box["ylo"], box["yhi"])
        ax.set_aspect(box["sx"] / box["sy"], adjustable="box")
        ax.set_xlabel(THETA_Y_LABEL)
    axes[0].set_ylabel(THETA_T_LABEL)
    if image is not None:
        fig.colorbar(image, cax=cax).set_label(bar_label)
    legend = legend_entries(seen, what)
    fig.legend(handles=legend, loc="lower center", ncol=min(len(legend), 3), frameon=False,
               bbox_to_anchor=(0.5, 0.0))
    return save(fig, figures_dir, name)


def panel_box(grids, arrows):
    """The arrow grid's spacing per axis (the landscape's without arrows), the limits (the
    landscape's cells and the arrow roots with room for a whole arrow) and the panel size:
    the aspect makes one arrow cell square on screen, so normalised arrows look equally
    long."""
    points = [(a["theta_y"], a["theta_theta"]) for a in arrows] or \
        [(x, y) for xu, yu, _, _ in grids.values() for x in xu for y in yu]
    sx = spacing([p[0] for p in points])
    sy = spacing([p[1] for p in points])
    sx = sx or sy or 1.0  # a single root: any spacing will do
    sy = sy or sx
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
    return {"sx": sx, "sy": sy, "xlo": xlo, "xhi": xhi, "ylo": ylo, "yhi": yhi, "ax_w": ax_w,
            "ax_h": ax_h}


def draw_grid(ax, grid, transform, norm, seen):
    """One engine's value function, success outline and minimum; (image, subtitle)."""
    xu, yu, cost, ok = grid
    xe, ye = cell_edges(xu), cell_edges(yu)
    image = ax.pcolormesh(xe, ye, np.ma.masked_invalid(transform(cost)), cmap=CMAP, norm=norm,
                          shading="flat", zorder=1)
    if np.isnan(cost).any():
        seen.add("nan")
    if ok.any():
        seen.add("success")
        # above the arrows: the region matters more than an arrow's tail
        outline_cells(ax, xe, ye, ok, colors="red", linewidths=1.8, zorder=4.5)
    subtitle = "no finite cost"
    if np.isfinite(cost).any():
        j, i = np.unravel_index(np.nanargmin(cost), cost.shape)
        ax.plot(xu[i], yu[j], "o", color="white", markeredgecolor="black", markersize=9, zorder=5)
        # + 0.0 turns a -0 grid coordinate into 0
        subtitle = f"minimum {np.nanmin(cost):.3g} at ({xu[i] + 0.0:.3g}, {yu[j] + 0.0:.3g})"
    return image, subtitle


def draw_marks(ax, changed, indeterminate):
    """The refinement's marks on one engine's panel; returns the kinds drawn."""
    kinds = set()
    if changed and changed[0]:  # the outcome at the reference step differs from the one drawn
        ax.plot(changed[0], changed[1], "o", markerfacecolor="none", markeredgecolor="orange",
                markersize=7, markeredgewidth=1.2, zorder=5.5)
        kinds.add("changed")
    if indeterminate and indeterminate[0]:
        ax.plot(indeterminate[0], indeterminate[1], "x", color="magenta", markersize=8,
                markeredgewidth=2, zorder=6)
        kinds.add("indeterminate")
    return kinds


def legend_entries(seen, what):
    """The legend's entries for what was drawn."""
    legend = [Line2D([], [], marker="o", linestyle="", color="white", markeredgecolor="black",
                     markersize=9, label="minimum of the grid")]
    entries = {
        "success": Line2D([], [], color="red", linewidth=1.8,
                          label="success region (the noise-free rollout inserts)"),
        "arrow": Line2D([], [], marker=r"$\rightarrow$", linestyle="", markersize=18,
                        markerfacecolor="white", markeredgecolor="black", markeredgewidth=0.6,
                        label=what),
        "zero": Line2D([], [], marker="o", linestyle="", color="black", markersize=4,
                       label="zero step"),
        "bad": Line2D([], [], marker="x", linestyle="", color="red", markersize=8,
                      label="non-finite step"),
        "nan": Rectangle((0, 0), 1, 1, facecolor=BAD_COLOUR, label="no finite cost"),
        "changed": Line2D([], [], marker="o", linestyle="", markerfacecolor="none",
                          markeredgecolor="orange", markersize=7, markeredgewidth=1.2,
                          label="outcome differs at the finer reference step"),
        "indeterminate": Line2D([], [], marker="x", linestyle="", color="magenta", markersize=8,
                                markeredgewidth=2,
                                label="indeterminate: tiny start perturbations change the outcome"),
    }
    legend += [entry for kind, entry in entries.items() if kind in seen]
    return legend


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
