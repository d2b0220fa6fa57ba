"""The example plugin's friction_sweep figure: per engine, the fraction of learned
policies that still succeed against the friction scale, one series per group and learner,
with the Wilson 95% intervals peglab computed (csv/friction_sweep_summary.csv)."""

import os

from peglab_plots import Skip, engines_of, plt, rate_axes, read_csv, save, wilson_yerr


def success_against_scale(csv_dir, figures_dir):
    """Per engine: success fraction against the friction scale."""
    rows = read_csv(os.path.join(csv_dir, "friction_sweep_summary.csv"),
                    numeric=("scale", "rate", "wilson_low", "wilson_high"),
                    text=("group", "backend", "learner"))
    if not rows:
        raise Skip("no learned policy to sweep (csv/friction_sweep_summary.csv is empty)")
    engines = engines_of(rows)
    fig, axes = plt.subplots(1, len(engines), figsize=(3.6 * len(engines), 3.4), sharey=True,
                             squeeze=False, constrained_layout=True)
    fig.suptitle("Learned policies that still succeed, friction scaled\n"
                 "(Wilson 95% intervals)")
    for ax, engine in zip(axes[0], engines):
        series = sorted({(r["group"], r["learner"]) for r in rows if r["backend"] == engine})
        for i, (group, learner) in enumerate(series):
            mine = sorted((r for r in rows if r["backend"] == engine and r["group"] == group
                           and r["learner"] == learner), key=lambda r: r["scale"])
            # a small multiplicative offset per series, so that equal curves stay visible
            dodge = 1.0 + 0.012 * (i - (len(series) - 1) / 2)
            ax.errorbar([r["scale"] * dodge for r in mine], [r["rate"] for r in mine],
                        yerr=wilson_yerr(mine),
                        fmt="o-", capsize=3, label=f"{group}, {learner}")
        ax.set_xscale("log", base=2)
        scales = sorted({r["scale"] for r in rows})
        ax.set_xticks(scales, [f"{x:g}" for x in scales], rotation=45)
        ax.minorticks_off()
        ax.set_title(engine)
        ax.set_xlabel("friction scale")
        rate_axes(ax)
        ax.legend(loc="best", fontsize=8)
    axes[0][0].set_ylabel("fraction still succeeding")
    return save(fig, figures_dir, "friction_sweep.png")
