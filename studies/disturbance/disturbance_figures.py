"""The disturbance studies' figure: success of the learned policies against the magnitude
of the pushes ([robustness]) or of the execution noise ([stability]), pooled over distinct
learned policies per policy kind, with the Wilson 95% intervals peglab computed
(csv/<table>_summary.csv)."""

import os

from peglab_plots import POLICY_LABEL, Skip, engines_of, plt, rate_axes, read_csv, save

STYLES = ["o-", "s--", "^-.", "d:"]  # one per policy kind


def success_against_magnitude(csv_dir, figures_dir, table, what):
    """Per engine, the pooled success rate and its Wilson band against the magnitude."""
    rows = read_csv(os.path.join(csv_dir, f"{table}_summary.csv"),
                    numeric=("magnitude", "rate", "wilson_low", "wilson_high"),
                    text=("backend", "policy"))
    if rows is None:
        raise Skip(f"no csv/{table}_summary.csv (the suite has no [{table}], or nothing learned)")
    engines = engines_of(rows)
    policies = sorted({r["policy"] for r in rows})
    fig, axes = plt.subplots(1, len(engines), figsize=(4.2 * len(engines), 3.6), sharey=True,
                             squeeze=False, constrained_layout=True)
    fig.suptitle(("Success under execution noise" if what == "noise" else
                  "Success under outside forces") +
                 ", pooled over distinct learned policies (Wilson 95% intervals)")
    for ax, engine in zip(axes[0], engines):
        for k, policy in enumerate(policies):
            mine = sorted((r for r in rows if r["backend"] == engine and r["policy"] == policy),
                          key=lambda r: r["magnitude"])
            if not mine:
                continue
            ms = [r["magnitude"] for r in mine]
            ax.fill_between(ms, [r["wilson_low"] for r in mine], [r["wilson_high"] for r in mine],
                            alpha=0.2)
            ax.plot(ms, [r["rate"] for r in mine], STYLES[k % len(STYLES)],
                    label=POLICY_LABEL.get(policy, policy))
        ax.set_title(engine)
        ax.set_xlabel("noise σ [N]" if what == "noise" else
                      "magnitude (impulse m/s, force N)")
        rate_axes(ax)
        ax.legend(loc="lower left")
    axes[0][0].set_ylabel("success rate")
    return save(fig, figures_dir, f"{table}.png")
