"""A depth-first search written in Python, as a plots agent, benchmarked
against the built-in bps on Island: the same C++ EpisodeRunner resets and
steps the environment and counts the episodes for both.

    .venv/bin/python examples/python/python_agent.py --seeds 10

prints one JSON line: the mean episodes of each over the seeds.
"""

import argparse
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
        if len(self.untried) == step:
            self.untried.append(rng.sample(range(self.actions), self.actions))
        return self.untried[step].pop()

    def observe(self, step, action, next_observation, matched):
        if matched:
            self.prefix.append(action)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--environment", default="island")
    arguments = parser.parse_args()
    episodes = {"python-dfs": [], "bps": []}
    for seed in range(1, arguments.seeds + 1):
        python_run = plots.learn(arguments.environment, agent=DepthFirst, seed=seed)
        bps_run = plots.learn(arguments.environment, agent="bps", seed=seed)
        assert python_run.learned and bps_run.learned
        episodes["python-dfs"].append(python_run.episodes)
        episodes["bps"].append(bps_run.episodes)
    print(json.dumps({"environment": arguments.environment, "seeds": arguments.seeds,
                      "mean_episodes": {name: statistics.mean(counts) for name, counts in episodes.items()}}))


if __name__ == "__main__":
    main()
