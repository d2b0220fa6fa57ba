"""The refinement study's figure: per refined point, each engine's deviation from its own
finest run against the physics step (csv/refinement.csv)."""

import math
import os

from peglab_plots import Skip, engines_of, plt, read_csv, save


def deviation_against_step(csv_dir, figures_dir):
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
