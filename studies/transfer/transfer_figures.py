"""The transfer study's figures: for each (learning group, learner), the success rate of the
policies learned on a source engine (rows) when run noise-free on a target engine (columns),
at the learning step or the refinement's reference step (counts from
csv/transfer_summary.csv)."""

import math
import os

from peglab_plots import (ENGINE_ORDER, LEARNER_ORDER, Normalize, Skip, learner_label, np,
                          ordered, plt, read_csv, save)


def transfer_matrices(csv_dir, figures_dir, role):
    """One matrix per (group, learner): successes / policies per source and target engine."""
    rows = read_csv(os.path.join(csv_dir, "transfer_summary.csv"),
                    numeric=("policies", "successes"),
                    text=("group", "learner", "source_backend", "target_backend", "role"))
    rows = [r for r in rows or [] if r["role"] == role]
    if not rows:
        raise Skip(f"transfer_summary.csv missing or without {role} rows")
    groups = list(dict.fromkeys(r["group"] for r in rows))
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
    image = None
    for k, ((group, learner), ax) in enumerate(zip(combos, panels)):
        mine = [r for r in rows if r["group"] == group and r["learner"] == learner]
        image = draw_matrix(ax, mine, sources, targets)
        if k % ncols == 0:  # only at the left: a y label would run into the panel before
            ax.set_ylabel("learned on")
        ax.set_title(f"{group}: {learner_label(learner)}")
    fig.colorbar(image, ax=panels[:len(combos)], shrink=0.8).set_label(
        "success rate (noise-free)")
    at = ("at the learning step" if role == "production"
          else "at the refinement's finer reference step")
    fig.suptitle("Transfer: policies learned on one engine, evaluated without noise on "
                 f"another {at}\n(cell text: successes / policies evaluated)")
    return save(fig, figures_dir, "transfer.png" if role == "production"
                else "transfer_reference.png")


def draw_matrix(ax, rows, sources, targets):
    """One (group, learner)'s matrix on ax; returns the image."""
    rate = np.full((len(sources), len(targets)), np.nan)
    for i, s in enumerate(sources):
        for j, t in enumerate(targets):
            cell = [r for r in rows if r["source_backend"] == s and r["target_backend"] == t]
            if cell and cell[0]["policies"] > 0:
                k, n = cell[0]["successes"], cell[0]["policies"]
                rate[i, j] = k / n
                ax.text(j, i, f"{k:.0f}/{n:.0f}", ha="center", va="center",
                        color="white" if rate[i, j] < 0.6 else "black")  # contrast
    image = ax.imshow(rate, cmap=plt.get_cmap("viridis"), norm=Normalize(0.0, 1.0))
    ax.set_xticks(range(len(targets)), targets)
    ax.set_yticks(range(len(sources)), sources)
    ax.set_xlabel("evaluated on")
    return image
