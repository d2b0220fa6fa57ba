"""The filmstrip study's figure (the seed's Fig. 1): on each engine the actuated body of a
learned episode at frames spread over its motion, among the fixed bodies (csv/filmstrip.csv,
csv/geometry.csv)."""

import math
import os

from peglab_plots import (CsvError, Normalize, Polygon, ScalarMappable, Skip, engines_of,
                          fixed_panels, plt, read_csv, rectangle_corners, save, truncated)


def filmstrip(csv_dir, figures_dir, actuated):
    """Fig. 1: per engine, the fixed bodies (grey) and the actuated body's outline at each
    listed step of a learned episode, light (early) to dark (final); `actuated` names its
    row of geometry.csv."""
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
    pegs = [g for g in geometry if g["name"] == actuated]
    if not pegs:
        raise CsvError(f"{os.path.join(csv_dir, 'geometry.csv')}: no row with name={actuated}")
    peg_hw, peg_hh = pegs[0]["half_width"], pegs[0]["half_height"]
    fixed = [g for g in geometry if g["name"] != actuated]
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
        title=f"Fig. 1: a learned noise-free episode on each engine ({actuated} outlines; grey: "
              f"the fixed bodies; +: final centre of the {actuated})")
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
