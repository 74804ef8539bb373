#!/usr/bin/env python3
"""The reference cross-check: episodes to learn a procedure, our `pg`
and `gail` against Stable-Baselines3's PPO, sb3-contrib's TRPO and
`imitation`'s GAIL, on the same environment and seeds.

    reference_crosscheck.py [--env SPEC] [--seeds N] [--first-seed S]
                            [--cap EPISODES] [--max-cpu-seconds S]
                            [--implementations LIST] [--plots-run PATH]
                            [--jsonl FILE]
    reference_crosscheck.py [--env SPEC] --summarise FILE...

Every run prints one JSON line (and appends it to --jsonl); the end prints a
table per implementation: median, min and max episodes over the seeds, the
capped runs (counted as the episodes they ran, a lower bound), and CPU
time; --summarise prints that table of recorded runs of SPEC.

The environment is the plots Python package's Gymnasium environment of SPEC
(default the 20-step, 5-action chain `chain(horizon=20,actions=5)`): reward 1
for a step that reproduces the demonstrated observation, and the episode
ends (terminated) at the first step that does not, or when all H steps have
been reproduced. That is the episode ending of our baselines
(docs/baselines.md, "The episode ending").

The references see what our networks see (docs/baselines.md, "The input"):
each observation feature one-hot and the step index one-hot. The wrapper
below gives a MultiDiscrete observation (per feature: the values the
demonstration shows, plus one slot for any other value; then the step),
which SB3 and `imitation` one-hot.

What is counted, per run (episodes are completed training episodes, counted
by a wrapper around the environment, as plots' EpisodeRunner counts ours):
- `episodes`: the first training episode that reproduced all H steps. This is
  what plots counts for every agent (the procedure is learned when one
  episode reproduces every demonstrated observation), so it is the figure
  the 1.5x target compares.
- `deterministic_episodes` (references only): the training episodes done when
  a deterministic rollout of the policy (the most probable action at each
  step; evaluation rollouts are not counted as training episodes), made
  before each rollout batch and at the end, first reproduced all H steps.
A run stops when both are known, or at --cap training episodes or
--max-cpu-seconds of CPU (then `capped` is true, `out_of_cpu_time` says
which, and the missing count is null).

The implementations:
- `pg`, `gail`: ours, through `plots-run --env SPEC --agent A --seed S --jsonl
  --max-episodes CAP` (the registered defaults).
- `ppo`: SB3 2.2.1 PPO, default `MlpPolicy` and PPO settings, the dense reward.
- `ppo-like-ours`: SB3 PPO with the settings of our `pg` (the network, the
  epochs, the minibatches, the step size, the entropy bonus, advantages not
  normalised, a rollout of 128 steps for our 8-episode batch:
  scripts/ppo_like_ours.py), the dense reward.
- `trpo`: sb3-contrib 2.2.1 TRPO, default settings, the dense reward.
- `gail-imitation`: imitation 1.0.1 GAIL, the reward net `BasicRewardNet` on
  (observation, next observation) only (use_action=False, use_done=False,
  RunningNorm input), the generator SB3 PPO; the settings of imitation's
  GAIL example (PPO batch_size=64, ent_coef=0, learning_rate=4e-4,
  gamma=0.95, n_epochs=5; demo_batch_size=1024, gen_replay_buffer_capacity=512,
  n_disc_updates_per_round=8). The demonstration is the environment's
  (the one plots' runs use); the trajectory's actions, which imitation's
  data format requires, are placeholders (zeros) the reward net does not
  use (use_action=False): it sees no actions.

torch runs on one thread (our learner is single-threaded too). The stack, in
a venv of its own over the distribution's CPU-only torch (docs/baselines.md):

    /usr/bin/python3 -m venv --system-site-packages .venv-ref
    .venv-ref/bin/pip install --no-deps stable-baselines3==2.2.1 \\
        gymnasium==0.29.1 cloudpickle farama-notifications \\
        sb3-contrib==2.2.1 imitation==1.0.1 tqdm==4.66.1 tensorboard==2.15.1 \\
        tensorboard-data-server==0.7.2 protobuf==4.25.3 absl-py==2.1.0
    .venv-ref/bin/pip install --no-deps <the plots wheel, cp311>

(tensorboard, protobuf and absl because imitation imports
torch.utils.tensorboard; nothing is logged there.)
"""

import argparse
import json
import math
import os
import resource
import statistics
import subprocess
import sys
import time

try:
    import gymnasium as gym
    import numpy as np
    import torch
    import plots  # noqa: F401  (registers plots/NAME-v0)
    from plots.gym import PlotsEnv
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.vec_env import DummyVecEnv

    from ppo_like_ours import ppo_like_ours
except ImportError as error:
    print(f"reference_crosscheck.py: error: {error}; see the install lines in this script's docstring",
          file=sys.stderr)
    sys.exit(2)

OURS = ("pg", "gail")
REFERENCES = ("ppo", "ppo-like-ours", "trpo", "gail-imitation")


class Procedure(gym.Wrapper):
    """The plots environment with the observation one-hot-able (MultiDiscrete:
    each feature's demonstrated values plus an 'other' slot, then the step),
    counting completed episodes and the first that reproduced all H steps."""

    def __init__(self, spec):
        super().__init__(PlotsEnv(spec))
        demo = np.asarray(self.env.demonstration.observations, dtype=np.int64)
        self.horizon = self.env.horizon
        self._codes = [{int(v): i for i, v in enumerate(sorted(set(demo[:, f])))} for f in range(demo.shape[1])]
        self.observation_space = gym.spaces.MultiDiscrete([len(c) + 1 for c in self._codes] + [self.horizon + 1])
        self.completed = 0
        self.learned_at = None
        self._step = 0

    def encode(self, observation, step):
        return np.asarray([codes.get(int(v), len(codes)) for codes, v in zip(self._codes, observation)] + [step],
                          dtype=np.int64)

    def reset(self, **kwargs):
        observation, info = self.env.reset(**kwargs)
        self._step = 0
        return self.encode(observation, 0), info

    def step(self, action):
        observation, reward, terminated, truncated, info = self.env.step(action)
        self._step += 1
        if terminated or truncated:
            self.completed += 1
            if info["matched_prefix"] == self.horizon and self.learned_at is None:
                self.learned_at = self.completed
        return self.encode(observation, min(self._step, self.horizon)), reward, terminated, truncated, info


def reproduces(policy, spec):
    """Whether the policy's deterministic rollout reproduces all H steps (on a
    separate environment: not a training episode)."""
    env = Procedure(spec)
    observation, _ = env.reset()
    for _ in range(env.horizon):
        action, _ = policy.predict(observation, deterministic=True)
        observation, _, terminated, truncated, info = env.step(int(action))
        if terminated or truncated:
            return info["matched_prefix"] == env.horizon
    return False


class Watch:
    """The deterministic check before each rollout batch, and the stop rule."""

    def __init__(self, env, spec, cap, max_cpu_seconds):
        self.env, self.spec, self.cap = env, spec, cap
        self.deadline = time.process_time() + max_cpu_seconds
        self.deterministic_at = None
        self.out_of_time = False

    def check(self, policy):
        if self.deterministic_at is None and reproduces(policy, self.spec):
            self.deterministic_at = self.env.completed

    def done(self):
        both = self.env.learned_at is not None and self.deterministic_at is not None
        self.out_of_time = not both and time.process_time() > self.deadline
        return both or self.env.completed >= self.cap or self.out_of_time


class WatchCallback(BaseCallback):
    def __init__(self, watch):
        super().__init__()
        self.watch = watch

    def _on_rollout_start(self):
        self.watch.check(self.model.policy)

    def _on_step(self):
        return not self.watch.done()


def run_sb3(algorithm, spec, seed, cap, max_cpu_seconds):
    env = Procedure(spec)
    watch = Watch(env, spec, cap, max_cpu_seconds)
    if algorithm == "ppo":
        model = PPO("MlpPolicy", env, seed=seed, device="cpu", verbose=0)
    elif algorithm == "ppo-like-ours":
        model = PPO("MlpPolicy", env, seed=seed, device="cpu", verbose=0, **ppo_like_ours(torch))
    else:
        from sb3_contrib import TRPO
        model = TRPO("MlpPolicy", env, seed=seed, device="cpu", verbose=0)
    callback = WatchCallback(watch)
    while not watch.done():
        model.learn(total_timesteps=100_000, callback=callback, reset_num_timesteps=False)
    watch.check(model.policy)
    return env, watch, model.num_timesteps


def run_gail(spec, seed, cap, max_cpu_seconds):
    from imitation.algorithms.adversarial.gail import GAIL
    from imitation.data import types
    from imitation.rewards.reward_nets import BasicRewardNet
    from imitation.util import logger as imitation_logger
    from imitation.util.networks import RunningNorm

    env = Procedure(spec)
    watch = Watch(env, spec, cap, max_cpu_seconds)
    venv = DummyVecEnv([lambda: env])
    venv.seed(seed)
    demo_observations = env.env.demonstration.observations
    trajectory = types.Trajectory(
        obs=np.stack([env.encode(o, min(t, env.horizon)) for t, o in enumerate(demo_observations)]),
        acts=np.zeros(len(demo_observations) - 1, dtype=np.int64),  # placeholders: the reward net reads no actions
        infos=None, terminal=True)
    demo_batch_size = 1024
    demonstrations = [trajectory] * math.ceil(demo_batch_size / (len(demo_observations) - 1))
    learner = PPO("MlpPolicy", venv, batch_size=64, ent_coef=0.0, learning_rate=4e-4, gamma=0.95, n_epochs=5,
                  seed=seed, device="cpu", verbose=0)
    reward_net = BasicRewardNet(venv.observation_space, venv.action_space, use_state=True, use_action=False,
                                use_next_state=True, use_done=False, normalize_input_layer=RunningNorm)
    trainer = GAIL(demonstrations=demonstrations, demo_batch_size=demo_batch_size, gen_replay_buffer_capacity=512,
                   n_disc_updates_per_round=8, venv=venv, gen_algo=learner, reward_net=reward_net,
                   allow_variable_horizon=True, init_tensorboard=False,
                   custom_logger=imitation_logger.configure(format_strs=[]))  # no per-round tables on stdout
    while not watch.done():
        watch.check(learner.policy)
        if watch.done():
            break
        trainer.train_gen(trainer.gen_train_timesteps)
        for _ in range(trainer.n_disc_updates_per_round):
            trainer.train_disc()
    watch.check(learner.policy)
    return env, watch, learner.num_timesteps


def run_reference(implementation, spec, seed, cap, max_cpu_seconds):
    torch.manual_seed(seed)
    cpu, wall = time.process_time(), time.perf_counter()
    if implementation == "gail-imitation":
        env, watch, steps = run_gail(spec, seed, cap, max_cpu_seconds)
    else:
        env, watch, steps = run_sb3(implementation, spec, seed, cap, max_cpu_seconds)
    return {"episodes": env.learned_at, "deterministic_episodes": watch.deterministic_at,
            "training_episodes": env.completed, "steps": steps,
            "capped": env.learned_at is None or watch.deterministic_at is None, "out_of_cpu_time": watch.out_of_time,
            "cpu_seconds": round(time.process_time() - cpu, 2), "wall_seconds": round(time.perf_counter() - wall, 2)}


def run_ours(plots_run, agent, spec, seed, cap):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    wall = time.perf_counter()
    completed = subprocess.run([plots_run, "--env", spec, "--agent", agent, "--seed", str(seed), "--jsonl",
                                "--max-episodes", str(cap)], capture_output=True, text=True)
    wall = time.perf_counter() - wall
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if completed.returncode not in (0, 1):
        raise RuntimeError(f"{plots_run} exited {completed.returncode}: {completed.stderr.strip()}")
    result = json.loads(completed.stdout)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    learned = result["outcome"] == "learned"
    return {"episodes": result["episodes"] if learned else None, "training_episodes": result["episodes"],
            "steps": result["steps"], "capped": not learned, "cpu_seconds": round(cpu, 2),
            "wall_seconds": round(wall, 2), "git_commit": result.get("git_commit")}


def summary(rows):
    print(f"{'implementation':<16} {'median':>8} {'min':>7} {'max':>7} {'det. median':>11} {'seeds':>5} "
          f"{'capped':>6} {'CPU s (total)':>13}")
    for implementation in sorted({r["implementation"] for r in rows}, key=lambda i: (i not in OURS, i)):
        own = [r for r in rows if r["implementation"] == implementation]
        learned = [r["episodes"] for r in own if r["episodes"] is not None]
        # A capped run counts as the training episodes it ran without learning
        # (a lower bound): the cap, or fewer if its CPU time ran out, or a few
        # more where a reference's rollout batch ran past the cap.
        counted = [r["episodes"] if r["episodes"] is not None else r["training_episodes"] for r in own]
        deterministic = [r.get("deterministic_episodes") for r in own]
        det = ("-" if implementation in OURS else
               f"{statistics.median([d if d is not None else r['training_episodes'] for d, r in zip(deterministic, own)]):.0f}"
               + ("+" if None in deterministic else ""))
        plus = "+" if len(learned) < len(own) else ""
        print(f"{implementation:<16} {statistics.median(counted):>7.0f}{plus:1} {min(counted):>7} {max(counted):>7}"
              f"{plus:1}{det:>11} {len(own):>5} {len(own) - len(learned):>6} "
              f"{sum(r['cpu_seconds'] for r in own):>13.1f}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--env", default="chain(horizon=20,actions=5)", help="a plots environment spec")
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--first-seed", type=int, default=1)
    parser.add_argument("--cap", type=int, default=50_000, help="training episodes per run")
    parser.add_argument("--max-cpu-seconds", type=float, default=900,
                        help="a reference run's CPU time limit (a run stopped by it is capped, out_of_cpu_time)")
    parser.add_argument("--implementations", default=",".join(OURS + REFERENCES))
    parser.add_argument("--plots-run", default=os.path.join(os.path.dirname(__file__), "..", "build", "apps",
                                                            "plots-run"))
    parser.add_argument("--jsonl", help="append each run's JSON line to this file")
    parser.add_argument("--summarise", nargs="*", metavar="FILE",
                        help="only print the table of these JSONL files' runs")
    args = parser.parse_args()
    if args.summarise:
        rows = [json.loads(line) for name in args.summarise for line in open(name) if line.strip()]
        summary([r for r in rows if r["env"] == args.env])
        return
    implementations = args.implementations.split(",")
    for implementation in implementations:
        if implementation not in OURS + REFERENCES:
            parser.error(f"--implementations: '{implementation}' is not one of {', '.join(OURS + REFERENCES)}")
    if any(i in OURS for i in implementations) and not os.access(args.plots_run, os.X_OK):
        parser.error(f"--plots-run: '{args.plots_run}' is not an executable (build plots-run, or name one)")
    torch.set_num_threads(1)
    rows = []
    for implementation in implementations:
        for seed in range(args.first_seed, args.first_seed + args.seeds):
            if implementation in OURS:
                row = run_ours(args.plots_run, implementation, args.env, seed, args.cap)
            else:
                row = run_reference(implementation, args.env, seed, args.cap, args.max_cpu_seconds)
            row = {"env": args.env, "implementation": implementation, "seed": seed, "cap": args.cap, **row}
            rows.append(row)
            line = json.dumps(row)
            print(line, flush=True)
            if args.jsonl:
                with open(args.jsonl, "a") as out:
                    out.write(line + "\n")
    summary(rows)


if __name__ == "__main__":
    main()
