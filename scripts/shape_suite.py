#!/usr/bin/env python3
"""Scores agents over a suite of procedure shapes by episodes / B_p.

A user's procedure is drawn from a shape, not fixed, so one registered
procedure says little: each shape here is many synthetic procedures
(`chain-sketch(...,seed=1..N)`, N = --procedures), each learned with every
agent for --seeds seeds by plots-bench. plots-bench divides each pair's mean
episodes by the procedure's information bound B_p = 1 + U_p (k - 1) / 2
(U_p: the steps in the first instance of each subtask under the true
alignment; no agent beats it in expectation over random first instances).
This prints, per shape and agent, the mean of episodes / B_p over the
procedures, with its standard error over procedures, as a Markdown table.

Shapes (--shapes, comma-separated; default all):
  default   chain-sketch: (b1 b2 b1 b3) x 2 + b1 b2, 3 labels
  gap       chain-sketch-gap: (b1 b2 b3 b4) x 3
  unique    chain-sketch-unique: b0 (b1 b2 b3 b4) x 3
  nested    sketch=r.c.c.r.c.c.r.c.c
  long      sketch=u1.L.u2.L.u3.L.u4.L, subtasks of 8-10 actions
  chance    sketch=a.b.c.a.b.c.a.b.c with 2 actions and subtasks of 2-3:
            distinct subtasks often have identical actions by chance
  random    a random sketch of 100 elements over 8 labels per procedure
            (Python's random.Random(procedure seed)), subtasks of 2-5

Example (from the repository root, Release build in build/):
  scripts/shape_suite.py --agents oracle,sketch,sketch-paper,auto --procedures 200 --seeds 5 --jobs 2

Exit codes: 0 done; 1 some run was not learned within the budget (its
episodes count as the budget, so the ratio is a lower bound, marked +);
2 bad arguments or plots-bench failed.
"""

import argparse
import json
import math
import os
import random
import subprocess
import sys
import tempfile

SHAPES = {
    "default": lambda seed: f"chain-sketch(seed={seed})",
    "gap": lambda seed: f"chain-sketch-gap(seed={seed})",
    "unique": lambda seed: f"chain-sketch-unique(seed={seed})",
    "nested": lambda seed: f"chain-sketch(sketch=r.c.c.r.c.c.r.c.c,seed={seed})",
    "long": lambda seed: (
        f"chain-sketch(sketch=u1.L.u2.L.u3.L.u4.L,min_subtask_length=8,max_subtask_length=10,seed={seed})"
    ),
    "chance": lambda seed: (
        f"chain-sketch(sketch=a.b.c.a.b.c.a.b.c,actions=2,min_subtask_length=2,max_subtask_length=3,seed={seed})"
    ),
    "random": lambda seed: f"chain-sketch(sketch={random_sketch(seed)},seed={seed})",
}


def random_sketch(seed, elements=100, labels=8):
    rng = random.Random(seed)
    return ".".join(f"s{rng.randrange(labels)}" for _ in range(elements))


def run_shape(bench, shape, agents, procedures, seeds, jobs, max_episodes):
    specs = [SHAPES[shape](seed) for seed in range(1, procedures + 1)]
    with tempfile.TemporaryDirectory() as scratch:
        out = os.path.join(scratch, "suite.json")
        command = [bench, "--envs", ",".join(specs), "--agents", ",".join(agents), "--seeds", str(seeds),
                   "--jobs", str(jobs), "--max-episodes", str(max_episodes), "--json", out]
        done = subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if done.returncode not in (0, 1) or not os.path.exists(out):
            sys.exit(f"shape_suite: plots-bench failed on shape '{shape}' (exit {done.returncode}): {done.stderr.strip()}")
        with open(out) as file:
            summary = json.load(file)["summary"]
    ratios = {agent: [] for agent in agents}
    censored = {agent: False for agent in agents}
    for pair in summary:
        if pair.get("not_applicable"):
            continue
        if pair.get("episodes_over_bound") is None:
            sys.exit(f"shape_suite: {pair['environment']} has no alignment, so no B_p")
        ratios[pair["agent"]].append(pair["episodes_over_bound"])
        censored[pair["agent"]] |= pair["episodes_lower_bound"]
    return ratios, censored


def cell(values, censored):
    if not values:
        return "n/a"
    mean = sum(values) / len(values)
    spread = math.sqrt(sum((v - mean) ** 2 for v in values) / (len(values) - 1)) if len(values) > 1 else 0.0
    return f"{mean:.3f}{'+' if censored else ''} ± {spread / math.sqrt(len(values)):.3f}"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bench", default="build/apps/plots-bench", help="the plots-bench executable")
    parser.add_argument("--agents", default="oracle,sketch,sketch-paper,auto", help="comma-separated agent specs")
    parser.add_argument("--shapes", default=",".join(SHAPES), help="comma-separated shapes (default: all)")
    parser.add_argument("--procedures", type=int, default=200, help="procedures per shape (chain seeds 1..N)")
    parser.add_argument("--seeds", type=int, default=5, help="agent seeds per procedure")
    parser.add_argument("--jobs", type=int, default=2, help="plots-bench threads")
    parser.add_argument("--max-episodes", type=int, default=30000, help="budget of each run")
    args = parser.parse_args()
    shapes = args.shapes.split(",")
    unknown = [shape for shape in shapes if shape not in SHAPES]
    if unknown:
        parser.error(f"unknown shape(s) {', '.join(unknown)}; known: {', '.join(SHAPES)}")
    if args.procedures < 2 or args.seeds < 1:
        parser.error("--procedures must be at least 2 and --seeds at least 1")
    if not os.access(args.bench, os.X_OK):
        parser.error(f"--bench: {args.bench} is not an executable (build plots-bench first)")
    # Agent specs may hold commas inside parentheses.
    agents, depth, current = [], 0, ""
    for char in args.agents + ",":
        if char == "," and depth == 0:
            agents.append(current)
            current = ""
            continue
        depth += {"(": 1, ")": -1}.get(char, 0)
        current += char

    print(f"mean episodes / B_p over {args.procedures} procedures x {args.seeds} seeds "
          f"(± standard error over procedures)\n")
    print("| shape | " + " | ".join(agents) + " |")
    print("|---|" + "---|" * len(agents))
    any_censored = False
    for shape in shapes:
        ratios, censored = run_shape(args.bench, shape, agents, args.procedures, args.seeds, args.jobs,
                                     args.max_episodes)
        any_censored |= any(censored.values())
        print(f"| {shape} | " + " | ".join(cell(ratios[a], censored[a]) for a in agents) + " |", flush=True)
    return 1 if any_censored else 0


if __name__ == "__main__":
    sys.exit(main())
