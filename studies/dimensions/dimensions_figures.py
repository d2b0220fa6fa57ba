"""The dimensions study's figure: the fraction of distinct runs that learned against p, the
basis functions per learned DOF, one colour per learner and one line style per set of
learned DOFs, with the Wilson 95% intervals peglab computed (csv/dimensions_summary.csv)."""

import os

from peglab_plots import (LEARNER_ORDER, Skip, engines_of, learner_colour, learner_label,
                          ordered, plt, rate_axes, read_csv, save, wilson_yerr)

STYLES = ["-", "--", ":", "-."]
SHIFT = 0.06  # in log10(p): keeps the intervals of one p apart


def learned_per_dimension(csv_dir, figures_dir):
    """Per engine: learned fraction of distinct runs against p."""
    rows = read_csv(os.path.join(csv_dir, "dimensions_summary.csv"),
                    numeric=("bases", "rate", "wilson_low", "wilson_high"),
                    text=("backend", "learner", "dofs"))
    if rows is None:
        raise Skip("no csv/dimensions_summary.csv (the suite has no [dimensions])")
    engines = engines_of(rows)
    bases = sorted({r["bases"] for r in rows})
    dof_sets = sorted({r["dofs"] for r in rows}, key=lambda d: (len(d), d))
    fig, axes = plt.subplots(1, len(engines), figsize=(max(6.0, 4.6 * len(engines)), 3.8),
                             sharey=True, squeeze=False, constrained_layout=True)
    fig.suptitle("Runs that learned against p, the basis functions per learned DOF\n"
                 "(Wilson 95% intervals; line style: the learned DOFs)")
    for ax, engine in zip(axes[0], engines):
        learners = ordered([r["learner"] for r in rows if r["backend"] == engine], LEARNER_ORDER)
        cases = [(lr, d) for lr in learners for d in dof_sets]
        for c, (learner, dofs) in enumerate(cases):
            mine = sorted((r for r in rows if r["backend"] == engine and r["learner"] == learner
                           and r["dofs"] == dofs), key=lambda r: r["bases"])
            if not mine:
                continue
            offset = 10 ** ((c - (len(cases) - 1) / 2) * SHIFT / max(1, len(cases) - 1))
            ax.errorbar([r["bases"] * offset for r in mine], [r["rate"] for r in mine],
                        yerr=wilson_yerr(mine),
                        fmt="o", capsize=3, linestyle=STYLES[dof_sets.index(dofs) % len(STYLES)],
                        color=learner_colour(learner),
                        label=f"{learner_label(learner)}, {dofs.replace('+', ', ')}")
        ax.set_xscale("log")
        ax.set_xticks(bases)
        ax.set_xticklabels([f"{p:.0f}" for p in bases])
        ax.minorticks_off()
        ax.set_title(engine)
        ax.set_xlabel("basis functions per learned DOF, p")
        rate_axes(ax)
        ax.legend(loc="best", fontsize=7)
    axes[0][0].set_ylabel("fraction of runs that learned")
    return save(fig, figures_dir, "dimensions.png")
