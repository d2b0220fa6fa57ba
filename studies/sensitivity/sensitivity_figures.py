"""The sensitivity study's figure: the fraction of runs that learned from each initial
theta, per engine, one series per group and learner, with the Wilson 95% intervals peglab
computed (csv/sensitivity_summary.csv)."""

import os

from peglab_plots import Skip, engines_of, plt, rate_axes, read_csv, save, wilson_yerr


def learned_per_start(csv_dir, figures_dir):
    """Per engine: learned fraction against the initial theta."""
    rows = read_csv(os.path.join(csv_dir, "sensitivity_summary.csv"),
                    numeric=("point", "rate", "wilson_low", "wilson_high"),
                    text=("group", "backend", "learner", "theta0"))
    if rows is None:
        raise Skip("no csv/sensitivity_summary.csv (the suite has no [sensitivity])")
    engines = engines_of(rows)
    points = sorted({r["point"] for r in rows})
    labels = {r["point"]: "(" + r["theta0"].replace(";", ", ") + ")" for r in rows}
    width_in = max(4.2, 0.9 * len(points) + 1.5)
    fig, axes = plt.subplots(1, len(engines), figsize=(width_in * len(engines), 3.8), sharey=True,
                             squeeze=False, constrained_layout=True)
    fig.suptitle("Runs that learned, per initial θ₀\n(Wilson 95% intervals)")
    for ax, engine in zip(axes[0], engines):
        cases = sorted({(r["group"], r["learner"]) for r in rows if r["backend"] == engine})
        width = 0.8 / max(1, len(cases))
        one_group = len({g for g, _ in cases}) == 1
        for c, (group, learner) in enumerate(cases):
            mine = sorted((r for r in rows if r["backend"] == engine and r["group"] == group
                           and r["learner"] == learner), key=lambda r: r["point"])
            xs = [r["point"] + (c - (len(cases) - 1) / 2) * width for r in mine]
            rate = [r["rate"] for r in mine]
            ax.errorbar(xs, rate, yerr=wilson_yerr(mine),
                        fmt="o", capsize=3, label=learner if one_group else f"{group}, {learner}")
        ax.set_title(engine)
        ax.set_xticks(points)
        ax.set_xticklabels([labels[p] for p in points], rotation=30, ha="right", fontsize=8)
        ax.set_xlabel("initial θ₀")
        rate_axes(ax)
        ax.legend(loc="best", fontsize=8)
    axes[0][0].set_ylabel("fraction of runs that learned")
    return save(fig, figures_dir, "sensitivity.png")
