#!/usr/bin/env python3
"""An animated GIF of a `peglab render` episode (matplotlib with pillow): the engines side
by side, the same drawing as the HTML player (grey fixed bodies, blue the actuated body,
green tracked bodies, red contact points with their normals).

Usage: render_gif.py --data EPISODE.json --gif OUT.gif [--frames N]
(`peglab render --gif OUT.gif` writes the JSON and runs this with an argument vector.)
"""
import argparse
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.animation import FuncAnimation, PillowWriter  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402

COLOURS = {"fixed": "#9a9a9a", "actuated": "#2f62c8", "tracked": "#2e9d4a", "dynamic": "#e08a1e"}


def corners(body, x, y, theta):
    c, s = math.cos(theta), math.sin(theta)
    hw, hh = body["half_width"], body["half_height"]
    return [(x + c * u * hw - s * v * hh, y + s * u * hw + c * v * hh)
            for u, v in ((-1, -1), (1, -1), (1, 1), (-1, 1))]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", required=True)
    parser.add_argument("--gif", required=True)
    parser.add_argument("--frames", type=int, default=60, help="frames in the GIF (at most)")
    args = parser.parse_args()
    with open(args.data) as f:
        data = json.load(f)
    bodies, engines = data["bodies"], data["engines"]
    steps = max(e["steps"] for e in engines)
    shown = sorted({round(k * steps / max(args.frames - 1, 1)) for k in range(args.frames)})

    xs, ys = [], []
    for e in engines:
        for frame in e["frames"]:
            for i, b in enumerate(bodies):
                x, y = frame[3 * i], frame[3 * i + 1]
                if x is None or y is None:
                    continue
                r = math.hypot(b["half_width"], b["half_height"])
                xs += [x - r, x + r]
                ys += [y - r, y + r]
    margin = 0.05 * max(max(xs) - min(xs), max(ys) - min(ys))
    xlim = (min(xs) - margin, max(xs) + margin)
    ylim = (min(ys) - margin, max(ys) + margin)

    fig, axes = plt.subplots(1, len(engines), figsize=(3.2 * len(engines), 3.0), squeeze=False)
    axes = axes[0]
    title = fig.suptitle("")

    def draw(step):
        for ax, e in zip(axes, engines):
            ax.clear()
            t = min(step, e["steps"])
            frame = e["frames"][t]
            for i, b in enumerate(bodies):
                x, y, th = frame[3 * i:3 * i + 3]
                if None in (x, y, th):
                    continue
                colour = COLOURS.get(b["role"], "#e08a1e")
                ax.add_patch(Polygon(corners(b, x, y, th), closed=True, facecolor=colour,
                                     alpha=0.35, edgecolor=colour, linewidth=1.2))
            span = 0.04 * (xlim[1] - xlim[0])
            for x, y, nx, ny in e["contacts"][t]:
                ax.plot([x, x + span * nx], [y, y + span * ny], color="#d62020", linewidth=1.0)
                ax.plot(x, y, "o", color="#d62020", markersize=2.5)
            state = "success" if e["success"] else "no success"
            if e["diverged"]:
                state = f"diverged after step {e['diverged_at']}"
            ax.set_title(f"{e['name']}: {state}", fontsize=9)
            ax.set_xlim(*xlim)
            ax.set_ylim(*ylim)
            ax.set_aspect("equal")
            ax.set_xticks([])
            ax.set_yticks([])
        title.set_text(f"{data['task']}, policy {data['policy']}: step {step} / {steps}, "
                       f"t = {step * data['control_period']:.2f} s")

    animation = FuncAnimation(fig, draw, frames=shown)
    animation.save(args.gif, writer=PillowWriter(fps=10))
    return 0


if __name__ == "__main__":
    sys.exit(main())
