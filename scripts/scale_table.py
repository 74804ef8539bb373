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
"""
import argparse
import json
import math
import statistics
import subprocess
import sys

PLAIN_AGENTS = {"bps", "rmax", "ucb"}  # on the plain chain; the others on the sketched chain


def run(binary, agent, horizon, seed, snapshots):
    command = [binary, "--agent", agent, "--horizon", str(horizon), "--seed", str(seed)]
    if agent in PLAIN_AGENTS:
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
    args = parser.parse_args()

    rows = []
    log = open(args.json, "a") if args.json else None
    for agent in args.agents.split(","):
        medians = []
        for horizon in (int(h) for h in args.horizons.split(",")):
            runs = [run(args.binary, agent, horizon, args.seed, not args.no_snapshots) for _ in range(args.repeats)]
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
            rows.append([agent, first["horizon"], first["episodes"], first["steps"], first["simulator_steps"],
                         f"{cpu:.3f}", f"{rss:.1f}", f"{wall / bare:.0f}" if bare > 0 else "-",
                         "" if first["learned"] else "not learned"])
        slope = exponent(medians)
        rows.append([agent, "exponent", "", "", "", f"H^{slope:.2f}" if slope is not None else "-", "", "", ""])

    header = ["agent", "H", "episodes", "steps", "simulator steps", "CPU s", "peak RSS MB",
              "wall / bare step loop", "note"]
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    for row in rows:
        print("| " + " | ".join(str(cell) for cell in row) + " |")


if __name__ == "__main__":
    main()
