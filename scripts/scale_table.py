#!/usr/bin/env python3
"""The scale table of docs/benchmarks.md: plots-scale runs on long chains.

For every agent and horizon it runs build/bench/plots-scale REPEATS times
(one process each, so peak RSS is the run's own), takes the median CPU time,
and prints a Markdown table with episodes, steps (the paper's count),
simulator steps (the compute), CPU seconds, peak RSS, the ratio of the run's
wall time to a bare loop of as many simulator steps, and the growth
exponent of CPU time fitted by least squares on log H.

  scripts/scale_table.py                        # the default table (a few minutes)
  scripts/scale_table.py --agents bps --horizons 1000,10000 --repeats 1
  scripts/scale_table.py --no-snapshots ...     # as before snapshots
  scripts/scale_table.py --json runs.jsonl      # also keep every run's JSON line
  scripts/scale_table.py --agents bps,nosketch,rmax,ucb --chains plain \
      --horizons 1000,10000,100000,1000000 --max-exponent 1.1   # the linearity check

Each agent runs on the chains given by --chains: "plain" (the chain of
`chain(horizon=H,actions=5)`, chain seed 1) for every agent but sketch and
oracle, which need a sketch; "sketched" (bench/sketch_chains.h) for every
agent but bps, rmax and ucb, which ignore the sketch. A horizon is skipped
when the run projected from the two before it (by their exponent) would
take more than --budget-seconds. With --max-exponent the script exits 1
if a fitted exponent is above it.
"""
import argparse
import json
import math
import statistics
import subprocess
import sys

NEEDS_SKETCH = {"sketch", "oracle"}        # cannot run on the plain chain
IGNORES_SKETCH = {"bps", "rmax", "ucb"}    # the sketched chain tells them nothing new


def run(binary, agent, horizon, seed, snapshots, plain):
    # A budget no run reaches: RMax+/UCB+ need about 1 + H(k-1) episodes.
    command = [binary, "--agent", agent, "--horizon", str(horizon), "--seed", str(seed),
               "--max-episodes", str(10 * horizon + 1000)]
    if plain:
        command.append("--plain")
    if not snapshots:
        command.append("--no-snapshots")
    # Peak RSS from /usr/bin/time: a child of Python would report Python's
    # own peak in its getrusage() (Linux keeps ru_maxrss across execve).
    finished = subprocess.run(["/usr/bin/time", "-f", "peak_rss_kb=%M"] + command, capture_output=True, text=True)
    if finished.returncode not in (0, 1):
        sys.exit(f"{' '.join(command)} failed ({finished.returncode}): {finished.stderr.strip()}")
    result = json.loads(finished.stdout)
    for line in finished.stderr.splitlines():
        if line.startswith("peak_rss_kb="):
            result["peak_rss_mb"] = int(line.split("=")[1]) / 1024.0
    return result


def exponent(points):
    """Least-squares slope of log(value) on log(H), or None with fewer than 2 points."""
    points = [(math.log(h), math.log(v)) for h, v in points if v > 0]
    if len(points) < 2:
        return None
    mean_x = sum(x for x, _ in points) / len(points)
    mean_y = sum(y for _, y in points) / len(points)
    sxx = sum((x - mean_x) ** 2 for x, _ in points)
    return sum((x - mean_x) * (y - mean_y) for x, y in points) / sxx


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--binary", default="build/bench/plots-scale")
    parser.add_argument("--agents", default="bps,rmax,ucb,sketch,nosketch,oracle")
    parser.add_argument("--horizons", default="1000,10000,100000")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--no-snapshots", action="store_true")
    parser.add_argument("--json", help="append every run's JSON line to this file")
    parser.add_argument("--chains", default="default",
                        help="plain, sketched, both, or default (bps, rmax, ucb plain; the others sketched)")
    parser.add_argument("--budget-seconds", type=float, default=60.0,
                        help="skip a horizon whose projected CPU time exceeds this")
    parser.add_argument("--max-exponent", type=float, help="exit 1 if a fitted CPU exponent exceeds this")
    args = parser.parse_args()

    rows = []
    over = []
    log = open(args.json, "a") if args.json else None
    cases = []
    for agent in args.agents.split(","):
        if args.chains == "default":
            kinds = ["plain"] if agent in IGNORES_SKETCH else ["sketched"]
        else:
            kinds = ["plain", "sketched"] if args.chains == "both" else [args.chains]
        for kind in kinds:
            if (kind == "plain" and agent in NEEDS_SKETCH) or (kind == "sketched" and agent in IGNORES_SKETCH):
                continue
            cases.append((agent, kind))
    for agent, kind in cases:
        medians = []
        label = agent if args.chains == "default" else f"{agent}, {kind}"
        for horizon in (int(h) for h in args.horizons.split(",")):
            if len(medians) >= 2:
                slope_so_far = exponent(medians[-2:]) or 1.0
                projected = medians[-1][1] * (horizon / medians[-1][0]) ** max(slope_so_far, 1.0)
                if projected > args.budget_seconds:
                    rows.append([label, horizon, "", "", "", f"(skipped: about {projected:.0f} s)", "", "", ""])
                    continue
            runs = [run(args.binary, agent, horizon, args.seed, not args.no_snapshots, kind == "plain")
                    for _ in range(args.repeats)]
            if log:
                for r in runs:
                    log.write(json.dumps(r) + "\n")
            first = runs[0]
            # Same seed, same run: the counts must not differ between repeats.
            assert all(r["episodes"] == first["episodes"] and r["simulator_steps"] == first["simulator_steps"] for r in runs)
            cpu = statistics.median(r["cpu_seconds"] for r in runs)
            wall = statistics.median(r["wall_seconds"] for r in runs)
            bare = statistics.median(r["bare_step_loop_seconds"] for r in runs)
            rss = statistics.median(r["peak_rss_mb"] for r in runs)
            medians.append((first["horizon"], cpu))
            rows.append([label, first["horizon"], first["episodes"], first["steps"], first["simulator_steps"],
                         f"{cpu:.3f}", f"{rss:.1f}", f"{wall / bare:.0f}" if bare > 0 else "-",
                         "" if first["learned"] else "not learned"])
        slope = exponent(medians)
        note = ""
        if slope is not None and args.max_exponent is not None:
            note = f"over {args.max_exponent}" if slope > args.max_exponent else f"<= {args.max_exponent}"
            if slope > args.max_exponent:
                over.append(label)
        span = f" (H = {medians[0][0]} .. {medians[-1][0]})" if medians else ""
        rows.append([label, "exponent" + span, "", "", "", f"H^{slope:.2f}" if slope is not None else "-", "", "",
                     note])

    header = ["agent", "H", "episodes", "steps", "simulator steps", "CPU s", "peak RSS MB",
              "wall / bare step loop", "note"]
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    for row in rows:
        print("| " + " | ".join(str(cell) for cell in row) + " |")
    if over:
        print(f"CPU exponent above {args.max_exponent}: {', '.join(over)}", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
