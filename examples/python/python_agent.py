"""A depth-first search written in Python, registered as the plots agent
`python-dfs` and benchmarked against the built-in bps on Island with
plots.bench: the same C++ EpisodeRunner resets and steps the environment
and counts the episodes for both.

    .venv/bin/python examples/python/python_agent.py --seeds 100

prints one JSON line: each agent's mean episodes over the seeds (and how
many runs learned). --processes N runs the jobs on a process pool: each
worker re-creates the registration from this module's DepthFirst.
"""

import argparse
import concurrent.futures
import json
import statistics

import plots


class DepthFirst:
    """Keeps the longest matched prefix; at the first unmatched step tries the
    untried actions in a random order (backtracking when none is left)."""

    name = "python-dfs"

    def start(self, task):
        self.actions = task["num_actions"]
        self.prefix, self.untried = [], []

    def begin_episode(self):
        while self.untried and not self.untried[-1]:  # every action failed here: back up
            self.untried.pop()
            if not self.prefix:
                return False  # every first action failed: no plan exists
            self.prefix.pop()
        return True

    def repeated_steps(self):
        return len(self.prefix)

    def propose(self, step, observation, rng):
        if step < len(self.prefix):  # the runner may ask for the matched prefix too
            return self.prefix[step]
        if len(self.untried) == step:
            self.untried.append(rng.sample(range(self.actions), self.actions))
        return self.untried[step].pop()

    def observe(self, step, action, next_observation, matched):
        if matched and step == len(self.prefix):
            self.prefix.append(action)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--environment", default="island")
    parser.add_argument("--processes", type=int, default=0, help="run on a process pool of this many workers")
    arguments = parser.parse_args()
    # It reads the demonstrated observations only: plots.bench compares it
    # with bps, which reads as much.
    plots.register_agent("python-dfs", DepthFirst, reads="observations", family="plan_search",
                         description="depth-first search over untried actions, in Python")
    executor = concurrent.futures.ProcessPoolExecutor(arguments.processes) if arguments.processes else None
    try:
        rows = plots.bench([arguments.environment], ["python-dfs", "bps"], seeds=arguments.seeds,
                           executor=executor)
    finally:
        if executor is not None:
            executor.shutdown()
    report = {"environment": arguments.environment, "seeds": arguments.seeds, "mean_episodes": {}, "learned": {}}
    for agent in ("python-dfs", "bps"):
        runs = [row for row in rows if row["agent"] == agent]
        report["mean_episodes"][agent] = statistics.mean(row["episodes"] for row in runs)
        report["learned"][agent] = sum(row["outcome"] == "learned" for row in runs)
    print(json.dumps(report))


if __name__ == "__main__":
    main()
