#!/usr/bin/env python3
"""Episodes to learn a continuous demo with cobyla and cobyla-sketch over many seeds.

Usage: arm_study.py [--bench PATH] [--env arm] [--seeds N] [--first-seed S] [--tolerance EPS]
                    [--learners A,B] [--jobs J] [--figure OUT.png]

Runs one benchmark, `plots-bench --envs ENV --agents A,B --seeds N
--first-seed S --jsonl FILE` (every learner A, default cobyla and
cobyla-sketch; any two agent specs, e.g. 'cobyla(continue_motion=true)'),
and prints, per learner, how many runs learned, the mean and sample
standard deviation of the episodes to learn, and the episodes spent on
steps whose subtask occurred earlier in the sketch ("repeated" steps, where
cobyla-sketch has a hypothesis) and on the other steps (from each run's
episodes_per_step); then the ratio of the means, the second learner's over
the first's. The table, CSV and JSON of the same runs are plots-bench's
own: `plots-bench --envs arm --agents cobyla,cobyla-sketch --seeds 20`. With
--figure it draws the mean episodes per step of both learners (matplotlib;
on Debian, /usr/bin/python3 has python3-matplotlib).
"""
import argparse
import json
import statistics
import os
import subprocess
import sys
import tempfile

DEFAULT_LEARNERS = "cobyla,cobyla-sketch"


def split_specs(text):
    """Agent specs separated by commas outside their parentheses."""
    specs, depth, current = [], 0, ""
    for character in text:
        depth += {"(": 1, ")": -1}.get(character, 0)
        if character == "," and depth == 0:
            specs.append(current)
            current = ""
        else:
            current += character
    return specs + [current]


def repeated_steps(sketch, alignment, horizon):
    """Steps at an offset that an earlier element with the same label also has."""
    repeated = [False] * horizon
    ends = list(alignment[1:]) + [horizon]
    for j, label in enumerate(sketch):
        for offset in range(ends[j] - alignment[j]):
            for earlier in range(j):
                if sketch[earlier] == label and offset < ends[earlier] - alignment[earlier]:
                    repeated[alignment[j] + offset] = True
    return repeated


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bench", default="build/apps/plots-bench", help="the plots-bench binary")
    parser.add_argument("--env", default="arm")
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--first-seed", type=int, default=1)
    parser.add_argument("--learners", default=DEFAULT_LEARNERS, help="two agent specs, separated by a comma")
    parser.add_argument("--tolerance", type=float)
    parser.add_argument("--jobs", type=int, default=2, help="plots-bench's threads")
    parser.add_argument("--figure", help="draw mean episodes per step into this PNG")
    args = parser.parse_args()
    learners = tuple(split_specs(args.learners))
    if len(learners) != 2:
        parser.error(f"--learners: needs two agent specs separated by a comma, got {args.learners!r}")
    seeds = range(args.first_seed, args.first_seed + args.seeds)

    with open("data/demos/%s.json" % args.env, encoding="utf-8") as handle:
        demo = json.load(handle)
    horizon = len(demo["observations"]) - 1
    repeated = repeated_steps(demo.get("sketch") or [], demo.get("alignment") or [0], horizon)
    tolerance = args.tolerance if args.tolerance is not None else demo["tolerance"]

    with tempfile.TemporaryDirectory() as scratch:
        runs_file = os.path.join(scratch, "runs.jsonl")
        command = [args.bench, "--envs", args.env, "--agents", ",".join(learners), "--seeds", str(args.seeds),
                   "--first-seed", str(args.first_seed), "--jobs", str(args.jobs), "--jsonl", runs_file]
        if args.tolerance is not None:
            command += ["--tolerance", repr(args.tolerance)]
        completed = subprocess.run(command, capture_output=True, text=True)
        if completed.returncode != 0:
            sys.stderr.write(completed.stdout + completed.stderr)
            return 2
        with open(runs_file, encoding="utf-8") as handle:
            records = [json.loads(line) for line in handle]
    results = {learner: sorted((r for r in records if r["agent"] == learner), key=lambda r: r["seed"])
               for learner in learners}
    for learner, runs in results.items():
        if len(runs) != len(seeds):
            sys.stderr.write(f"arm_study.py: {learner}: {len(runs)} runs of {len(seeds)} (not applicable to {args.env}?)\n")
            return 2

    print("command: " + " ".join(sys.argv))
    print(f"{args.env}: H = {horizon}, {sum(repeated)} repeated steps, tolerance "
          f"{tolerance}, seeds {seeds[0]}..{seeds[-1]}")
    means = {}
    for learner, runs in results.items():
        episodes = [run["episodes"] for run in runs]
        learned = sum(run["outcome"] == "learned" for run in runs)
        on_repeated = [sum(n for n, r in zip(run["episodes_per_step"], repeated) if r) for run in runs]
        on_first = [sum(n for n, r in zip(run["episodes_per_step"], repeated) if not r) for run in runs]
        backtracks = sum(run["backtracks"] for run in runs)
        means[learner] = statistics.mean(episodes)
        means[learner + ":repeated"] = statistics.mean(on_repeated)
        print(f"  {learner:14s} learned {learned}/{len(runs)}  episodes mean {statistics.mean(episodes):7.1f}  "
              f"sd {statistics.stdev(episodes):6.1f}  min {min(episodes)}  max {max(episodes)}  "
              f"| repeated steps {statistics.mean(on_repeated):6.1f} (sd {statistics.stdev(on_repeated):5.1f})  "
              f"other steps {statistics.mean(on_first):6.1f} (sd {statistics.stdev(on_first):5.1f})  "
              f"backtracks {backtracks}")
    first, second = learners
    print(f"  ratio of mean episodes, {second} / {first}: {means[second] / means[first]:.3f}")
    if means[first + ":repeated"] > 0:
        print(f"  ratio on repeated steps only: {means[second + ':repeated'] / means[first + ':repeated']:.3f}")

    if args.figure:
        try:
            import matplotlib

            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError as error:
            sys.stderr.write(f"arm_study.py: --figure needs matplotlib ({error}); run with /usr/bin/python3\n")
            return 3
        fig, axes = plt.subplots(figsize=(9, 3.8), dpi=120)
        width = 0.4
        steps = range(horizon)
        for k, learner in enumerate(learners):
            runs = results[learner]
            per_step = [statistics.mean(run["episodes_per_step"][t] for run in runs) for t in steps]
            axes.bar([t + (k - 0.5) * width for t in steps], per_step, width, label=f"{learner} (mean {means[learner]:.0f} episodes)")
        for t in steps:
            if repeated[t]:
                axes.axvspan(t - 0.5, t + 0.5, color="#eeeeee", zorder=0)
        sketch = demo.get("sketch") or []
        alignment = demo.get("alignment") or []
        top = axes.get_ylim()[1] * 1.3  # room for the labels and the legend
        axes.set_ylim(0, top)
        for j, label in enumerate(sketch):
            axes.axvline(alignment[j] - 0.5, color="#999999", linewidth=0.8)
            axes.text(alignment[j] - 0.3, top * 0.95, label, fontsize=8, va="top")
        axes.set_xlabel("step (shaded: a step whose subtask occurred earlier)")
        axes.set_ylabel("episodes (mean over seeds)")
        axes.set_title(f"{args.env}: episodes spent per step, seeds {seeds[0]}..{seeds[-1]}")
        axes.legend(fontsize=8, loc="upper center", ncol=2, bbox_to_anchor=(0.5, 0.86))
        fig.tight_layout()
        fig.savefig(args.figure)
        print(f"figure: {args.figure}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
