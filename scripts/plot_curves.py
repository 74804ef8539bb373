#!/usr/bin/python3
"""Draw plots-bench learning curves: one panel per environment, one line per
agent, the fraction of the procedure learned (the longest demonstrated prefix
reproduced so far, over H) against episodes on a log scale, the mean over
seeds with a shaded band.

    plot_curves.py CURVES.json OUT.png

CURVES.json is what `plots-bench --plot OUT.png` writes (by default next to
the plot, as OUT.curves.json), so a figure can be redrawn without rerunning
the benchmark. Run it with an interpreter that has matplotlib: on Debian,
/usr/bin/python3 with python3-matplotlib (scripts/setup.sh installs it).
"""

import json
import math
import sys

LINE_STYLES = ["-", "--", "-.", ":"]


def fail(message, status=2):
    print(f"plot_curves.py: error: {message}", file=sys.stderr)
    sys.exit(status)


def main(argv):
    if len(argv) != 3 or argv[1] in ("-h", "--help"):
        print(__doc__.strip(), file=sys.stderr)
        return 0 if len(argv) == 2 and argv[1] in ("-h", "--help") else 2
    curves_path, output_path = argv[1], argv[2]

    try:
        import matplotlib

        matplotlib.use("Agg")  # no display needed
        import matplotlib.pyplot as plt
    except ImportError:
        fail(
            f"matplotlib is not available to {sys.executable}; install the distribution's "
            "python3-matplotlib (scripts/setup.sh) and run this script with /usr/bin/python3, "
            "or point PLOTS_PYTHON at an interpreter that has matplotlib"
        )

    try:
        with open(curves_path, encoding="utf-8") as stream:
            data = json.load(stream)
    except OSError as error:
        fail(f"{curves_path}: cannot read: {error.strerror}")
    except json.JSONDecodeError as error:
        fail(f"{curves_path}: malformed JSON at line {error.lineno}, column {error.colno}: {error.msg}")

    try:
        grid = data["episodes"]
        panels = data["environments"]
        band = data.get("band", "")
        seeds = data.get("seeds")
    except (KeyError, TypeError) as error:
        fail(f"{curves_path}: missing field {error}")
    if not panels:
        fail(f"{curves_path}: no environments to plot")

    columns = min(len(panels), 2)
    rows = math.ceil(len(panels) / columns)
    figure, axes = plt.subplots(rows, columns, figsize=(6.0 * columns, 4.2 * rows), squeeze=False)
    for index, panel in enumerate(panels):
        axis = axes[index // columns][index % columns]
        # Show the curves up to the longest run in this environment.
        limit = max(1, panel.get("max_episodes_observed", grid[-1]))
        shown = next((i for i, e in enumerate(grid) if e >= limit), len(grid) - 1) + 1
        x = grid[:shown]
        for number, agent in enumerate(panel["agents"]):
            mean, lower, upper = agent["mean"][:shown], agent["lower"][:shown], agent["upper"][:shown]
            label = f"{agent['name']} ({agent['learned']}/{agent['runs']} learned)"
            # Agents that choose alike (rmax and ucb on a Markov domain) draw
            # the same curve; line styles keep both visible.
            style = LINE_STYLES[number % len(LINE_STYLES)]
            (line,) = axis.plot(x, mean, label=label, linewidth=1.6, linestyle=style)
            axis.fill_between(x, lower, upper, color=line.get_color(), alpha=0.18, linewidth=0)
        axis.set_xscale("log")
        axis.set_xlim(1, max(2, x[-1]))
        axis.set_ylim(0, 1.02)
        axis.set_title(f"{panel['name']} (H = {panel['horizon']})")
        axis.set_xlabel("episodes (log scale)")
        axis.set_ylabel("fraction of procedure learned")
        axis.grid(True, which="major", alpha=0.3)
        axis.legend(loc="upper left", fontsize="small")
    for index in range(len(panels), rows * columns):
        axes[index // columns][index % columns].set_visible(False)
    caption = f"mean over {seeds} seeds; band: {band}" if seeds else f"band: {band}"
    figure.suptitle(f"plots-bench learning curves ({caption})", fontsize="medium")
    figure.tight_layout()
    try:
        figure.savefig(output_path, dpi=110)
    except OSError as error:
        fail(f"{output_path}: cannot write: {error.strerror}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
