#!/usr/bin/env python3
"""Merge the curve data of several plots-bench runs into one file for
plot_curves.py, so that a figure can show agents that were run separately
(docs/baselines.md's Figure 3 analogue: the quick agents in one run, the
slow policy-gradient baselines per domain in others).

    merge_curves.py OUT.json INPUT [INPUT ...]

Each INPUT is CURVES.json (what `plots-bench --plot X.png` writes as
X.curves.json), optionally followed by =NAME,NAME,... to take only the
agents of those registered names from that file (`=modular` takes
`modular(learning_rate=0.003)`).
Panels are merged by environment, in the order environments first appear.
An agent replaces an earlier agent of the same environment whose name
before any '(' is the same, so a tuned run `pg(width=128)` given later
replaces `pg`. Every input must share the episode grid and the seed count.
"""

import json
import sys


def fail(message):
    print(f"merge_curves.py: error: {message}", file=sys.stderr)
    sys.exit(2)


def base_name(agent):
    return agent.split("(", 1)[0]


def main(argv):
    if len(argv) < 3 or argv[1] in ("-h", "--help"):
        print(__doc__.strip(), file=sys.stderr)
        return 0 if len(argv) == 2 and argv[1] in ("-h", "--help") else 2
    merged = None
    panels = {}  # environment -> panel, in insertion order
    for argument in argv[2:]:
        path, _, selection = argument.partition("=")
        wanted = set(selection.split(",")) if selection else None
        try:
            with open(path, encoding="utf-8") as stream:
                data = json.load(stream)
        except (OSError, json.JSONDecodeError) as error:
            fail(f"{path}: {error}")
        if merged is None:
            merged = {key: data[key] for key in data if key != "environments"}
        elif data["episodes"] != merged["episodes"] or data.get("seeds") != merged.get("seeds"):
            fail(f"{path}: another episode grid or seed count than {argv[2]}")
        found = set()
        for panel in data["environments"]:
            target = panels.setdefault(panel["name"], {**panel, "agents": []})
            target["max_episodes_observed"] = max(target["max_episodes_observed"], panel["max_episodes_observed"])
            for agent in panel["agents"]:
                if wanted is not None and base_name(agent["name"]) not in wanted:
                    continue
                found.add(base_name(agent["name"]))
                kept = [a for a in target["agents"] if base_name(a["name"]) != base_name(agent["name"])]
                target["agents"] = kept + [agent]
        if wanted is not None and wanted - found:
            fail(f"{path}: no agent {', '.join(sorted(wanted - found))}")
    merged["environments"] = list(panels.values())
    with open(argv[1], "w", encoding="utf-8") as stream:
        json.dump(merged, stream, separators=(",", ":"))  # one line, as plots-bench writes it
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
