#!/usr/bin/env python3
"""Draw the demonstrated and the learned end-effector paths of a continuous run.

Usage: plot_arm.py FIGURE.json OUT.png

FIGURE.json is written by `plots-run --plot` (plots::path_figure_json): the
demonstrated and learned 2-D paths, the sketch and alignment (the demonstrated
path is coloured by sketch element), the tolerance (drawn as a circle round
every demonstrated point) and the scene's shapes after reset and after the
learned plan (the bowl, the arm's links).

Needs matplotlib; on Debian that is python3-matplotlib for /usr/bin/python3.
"""
import json
import sys


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib.patches import Circle
    except ImportError as error:
        sys.stderr.write(f"plot_arm.py: matplotlib is not available ({error}); install python3-matplotlib\n")
        return 3

    with open(argv[1], encoding="utf-8") as handle:
        figure = json.load(handle)

    demonstrated = figure["demonstrated"]
    learned = figure["learned"]
    tolerance = figure["tolerance"]
    sketch = figure.get("sketch") or []
    alignment = figure.get("alignment") or []

    fig, axes = plt.subplots(figsize=(8, 6.5), dpi=120)

    def draw_scene(shapes, style):
        for shape in shapes:
            if shape["kind"] == "circle":
                (x, y), = shape["points"]
                axes.add_patch(Circle((x, y), shape["radius"], fill=True, facecolor="#f3e6c8",
                                      edgecolor="#a0804a", linewidth=2, zorder=0,
                                      label=shape["label"] if style == "start" else None))
            else:
                xs = [p[0] for p in shape["points"]]
                ys = [p[1] for p in shape["points"]]
                if style == "start":
                    axes.plot(xs, ys, "-o", color="#888888", linewidth=5, alpha=0.45, markersize=6, zorder=1,
                              label=f"{shape['label']} at reset")
                else:
                    axes.plot(xs, ys, "-o", color="#444444", linewidth=3, alpha=0.35, markersize=4, zorder=1,
                              label=f"{shape['label']} after the learned plan")

    draw_scene(figure.get("scene_start", []), "start")
    draw_scene([s for s in figure.get("scene_end", []) if s["kind"] != "circle"], "end")

    # The demonstration, one colour per sketch element (observation t + 1
    # follows action t, so element j covers points alignment[j] .. next start).
    colours = plt.get_cmap("tab10")
    if sketch and alignment:
        label_colour = {}
        for label in sketch:
            label_colour.setdefault(label, colours(len(label_colour)))
        bounds = list(alignment) + [len(demonstrated) - 1]
        seen = set()
        for j, label in enumerate(sketch):
            segment = demonstrated[bounds[j]:bounds[j + 1] + 1]
            axes.plot([p[0] for p in segment], [p[1] for p in segment], "-", color=label_colour[label],
                      linewidth=2.2, zorder=2, label=f"demonstrated: {label}" if label not in seen else None)
            seen.add(label)
    else:
        axes.plot([p[0] for p in demonstrated], [p[1] for p in demonstrated], "-", color=colours(0),
                  linewidth=2.2, zorder=2, label="demonstrated")
    for x, y in demonstrated:
        axes.add_patch(Circle((x, y), tolerance, fill=False, edgecolor="#999999", linewidth=0.6, zorder=2))
    axes.plot([], [], "o", markerfacecolor="none", markeredgecolor="#999999",
              label=f"tolerance {tolerance:g}")

    if learned:
        axes.plot([p[0] for p in learned], [p[1] for p in learned], "--.", color="black", linewidth=1.2,
                  markersize=5, zorder=3, label=figure.get("learned_label") or "learned")

    axes.plot([demonstrated[0][0]], [demonstrated[0][1]], "s", color="green", markersize=8, zorder=4, label="start")
    axes.set_aspect("equal", adjustable="datalim")
    axes.set_xlabel("x (m)")
    axes.set_ylabel("y (m)")
    axes.set_title(figure.get("title", ""))
    axes.grid(True, linewidth=0.3)
    axes.legend(loc="best", fontsize=8, framealpha=0.85)
    fig.tight_layout()
    fig.savefig(argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
