"""Gymnasium's Pendulum learned by the continuous agents: a demonstration
recorded from labelled blocks of torques (push, brake, push again), then
cobyla-sketch (which starts the second push from the first's torques) and
cobyla (random starts) over seeds; the C++ ContinuousEpisodeRunner counts
the episodes.

    .venv/bin/python examples/python/pendulum.py --seeds 20

prints one JSON line: each agent's mean episodes over the seeds and how many
runs learned.
"""

import argparse
import json
import statistics

import gymnasium

import plots

# Inside the torque box (+-2): see docs/python.md, "Continuous Gymnasium
# environments".
BLOCKS = [("swing", [[1.5]] * 6), ("brake", [[-1.0]] * 4), ("swing", [[1.5]] * 6)]
TOLERANCE = 0.01


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20)
    arguments = parser.parse_args()
    demo = plots.record_demonstration("Pendulum-v1", blocks=BLOCKS, tolerance=TOLERANCE)
    report = {"environment": "Pendulum-v1", "horizon": demo.horizon, "tolerance": TOLERANCE,
              "seeds": arguments.seeds, "mean_episodes": {}, "learned": {}}
    for agent in ("cobyla-sketch", "cobyla"):
        runs = [plots.learn(gymnasium.make("Pendulum-v1"), demo=demo, agent=agent, seed=seed)
                for seed in range(1, arguments.seeds + 1)]
        report["mean_episodes"][agent] = statistics.mean(run.episodes for run in runs)
        report["learned"][agent] = sum(run.learned for run in runs)
    print(json.dumps(report))


if __name__ == "__main__":
    main()
