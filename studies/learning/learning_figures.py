"""The learning study's figures: Fig. 5, learning curves of one learning group (median and
quartiles over seeds of the noise-free cost against rollouts, computed by peglab in
csv/learning_curves.csv; seeds learned and the Kaplan-Meier median rollouts to success from
csv/learning_summary.csv), and its success curves (the fraction of seeds learned against
rollouts with its band, csv/success_curves.csv)."""

import math
import os

from peglab_plots import (POLICY_LABEL, LEARNER_ORDER, Skip, engines_of,
                          learner_colour, learner_label, log_ticks, np, ordered, plt,
                          read_csv, save, wrapped_title)

LOG_DECADES = 1.0  # log y-axis for learning curves above this span
PANEL_WIDTH = 4.6  # inches per engine panel


def learning_curves(csv_dir, figures_dir, group):
    """Fig. 5: per engine, noise-free cost against rollouts of each learner of one learning
    group: median over seeds and interquartile band; a dotted line at the median rollouts
    to first success of a learner when at least half of its seeds learned."""
    rows = read_csv(os.path.join(csv_dir, "learning_curves.csv"),
                    numeric=("rollouts", "runs", "q25", "median", "q75"),
                    text=("group", "backend", "learner"))
    summary = read_csv(os.path.join(csv_dir, "learning_summary.csv"),
                       numeric=("seeds", "learned", "success_line"),
                       text=("group", "policy", "backend", "learner"))
    rows = [r for r in rows or [] if r["group"] == group]
    summary = [s for s in summary or [] if s["group"] == group]
    if not rows or not summary:
        raise Skip(f"no rows of group {group} in learning_curves.csv or learning_summary.csv")
    policy = POLICY_LABEL.get(summary[0]["policy"], summary[0]["policy"])
    engines = engines_of(rows)
    learners = ordered([r["learner"] for r in rows], LEARNER_ORDER)
    values = np.array([r[q] for r in rows for q in ("q25", "median", "q75")])
    values = values[np.isfinite(values)]
    log_y = values.size > 0 and values.min() > 0 and \
        math.log10(values.max() / values.min()) > LOG_DECADES
    fig, axes = plt.subplots(1, len(engines), figsize=(PANEL_WIDTH * len(engines), 5.0),
                             squeeze=False, sharex=True, sharey=True, layout="constrained")
    for ax, engine in zip(axes[0], engines):
        for learner in learners:
            draw_learner(ax, engine, learner, rows, summary)
        ax.set_title(f"{policy} on {engine}")
        ax.set_xlabel("rollouts")
        if log_y:
            ax.set_yscale("log")
            log_ticks(ax)
        ax.grid(True, which="major", color="0.88", linewidth=0.6)
        ax.set_xlim(left=0)
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), frameon=False)
    axes[0][0].set_ylabel("noise-free cost" + (" (log scale)" if log_y else ""))
    wrapped_title(fig, f"Fig. 5: learning with the {policy} policy (group {group}). Line: "
                  "median over seeds; band: interquartile range; runs that learned the task "
                  "are carried forward at their final cost; dotted line: Kaplan-Meier median "
                  "rollouts to success over all seeds, runs that did not learn censored at "
                  "their budget (drawn if at least half the seeds learned)")
    return save(fig, figures_dir, f"fig5_{group}.png")


def draw_learner(ax, engine, learner, rows, summary):
    """One learner's curve, band and success line on one engine's panel."""
    mine = [r for r in rows if r["backend"] == engine and r["learner"] == learner]
    total = [s for s in summary if s["backend"] == engine and s["learner"] == learner]
    if not mine or not total:
        return
    s = total[0]
    colour = learner_colour(learner)
    label = f"{learner_label(learner)}: {s['learned']:.0f}/{s['seeds']:.0f} seeds learned"
    if math.isfinite(s["success_line"]):
        label += f", median {s['success_line']:.0f} rollouts"
        ax.axvline(s["success_line"], color=colour, linestyle=":", linewidth=2.0, zorder=3)
    grid = [r["rollouts"] for r in mine]
    ax.fill_between(grid, [r["q25"] for r in mine], [r["q75"] for r in mine], step="post",
                    color=colour, alpha=0.22, linewidth=0)
    ax.plot(grid, [r["median"] for r in mine], drawstyle="steps-post", color=colour,
            linewidth=1.8, label=label)


def success_curves(csv_dir, figures_dir, group):
    """Per engine, the fraction of seeds that have learned against rollouts for each learner
    of one learning group: 1 - the Kaplan-Meier survival (runs that did not learn are
    censored at their last rollout) and its pointwise 95% band, as peglab computed them."""
    rows = read_csv(os.path.join(csv_dir, "success_curves.csv"),
                    numeric=("rollouts", "at_risk", "learned_now", "fraction_learned", "low",
                             "high"),
                    text=("group", "backend", "learner"))
    rows = [r for r in rows or [] if r["group"] == group]
    if not rows:
        raise Skip(f"no rows of group {group} in success_curves.csv")
    engines = engines_of(rows)
    learners = ordered([r["learner"] for r in rows], LEARNER_ORDER)
    fig, axes = plt.subplots(1, len(engines), figsize=(PANEL_WIDTH * len(engines), 4.4),
                             squeeze=False, sharex=True, sharey=True, layout="constrained")
    for ax, engine in zip(axes[0], engines):
        for learner in learners:
            mine = [r for r in rows if r["backend"] == engine and r["learner"] == learner]
            if not mine:
                continue
            colour = learner_colour(learner)
            grid = [r["rollouts"] for r in mine]
            ax.fill_between(grid, [r["low"] for r in mine], [r["high"] for r in mine],
                            step="post", color=colour, alpha=0.18, linewidth=0)
            ax.plot(grid, [r["fraction_learned"] for r in mine], drawstyle="steps-post",
                    color=colour, linewidth=1.8, label=learner_label(learner))
        ax.set_title(engine)
        ax.set_xlabel("rollouts")
        ax.set_ylim(-0.02, 1.02)
        ax.set_xlim(left=0)
        ax.grid(True, which="major", color="0.88", linewidth=0.6)
        ax.legend(loc="lower right", frameon=False)
    axes[0][0].set_ylabel("fraction of seeds learned")
    wrapped_title(fig, f"Seeds learned against rollouts (group {group}): Kaplan-Meier, runs "
                  "that did not learn censored at their budget; band: pointwise 95% "
                  "(Greenwood, log-log)")
    return save(fig, figures_dir, f"success_{group}.png")
