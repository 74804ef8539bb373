#!/usr/bin/env python3
"""Stable-Baselines3 PPO's speed on the procedure bench/neural.cpp times our
`pg` on: the 20-step, 5-action synthetic chain (exactly one action advances
at each step, any other ends the episode; the observation is the position,
as plots' SyntheticChain gives it), with the dense per-step reward (1 for a
reproduced step). Prints environment steps per CPU second and per wall
second of PPO's learn(), and the episodes it took to learn the chain.

    sb3_ppo_speed.py [--settings default|ours] [--timesteps N] [--seed S]
                     [--seeds N] [--until-learned]

--settings default: SB3's default MlpPolicy and PPO settings (two hidden
layers of 64 units for the policy and for the critic, 10 epochs a rollout
of 2,048 steps). --settings ours: those of our `pg`, the same work per step
as ours (scripts/ppo_like_ours.py): the comparison at equal work.

--until-learned: each run goes on (in rollouts) until an episode reproduced
all H steps, or --timesteps; --seeds N runs seeds S..S+N-1 and prints each
run's episodes and the totals.

This is the reference side of docs/baselines.md's "Speed" (a benchmark, not a
test). It needs SB3 (2.2.1 or 2.3.2) and Gymnasium 0.29 over the
distribution's CPU-only torch, in a venv of their own (PyPI's torch pulls
CUDA wheels): `scripts/setup_python.sh --with-sb3` makes one (.venv-sb3,
SB3 2.3.2), or by hand:

    /usr/bin/python3 -m venv --system-site-packages .venv-ref
    .venv-ref/bin/pip install --no-deps stable-baselines3==2.2.1 \
        gymnasium==0.29.1 cloudpickle farama-notifications

--no-deps because the distribution's torch reports its version as
1.13.0a0+gitunknown, which fails SB3's torch>=1.13 requirement.
"""

import argparse
import sys
import time

try:
    import gymnasium as gym
    import numpy as np
    import stable_baselines3
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback

    from ppo_like_ours import ppo_like_ours
except ImportError as error:
    print(f"sb3_ppo_speed.py: error: {error}; see the install lines in this script's docstring", file=sys.stderr)
    sys.exit(2)

HORIZON = 20
ACTIONS = 5


class Chain(gym.Env):
    """One correct action per step; a wrong one ends the episode (reward 0)."""

    def __init__(self, seed):
        self.correct = np.random.default_rng(seed).integers(ACTIONS, size=HORIZON)
        self.observation_space = gym.spaces.Discrete(HORIZON + 1)
        self.action_space = gym.spaces.Discrete(ACTIONS)
        self.position = 0

    def reset(self, seed=None, options=None):
        super().reset(seed=seed)
        self.position = 0
        return self.position, {}

    def step(self, action):
        if action != self.correct[self.position]:
            return self.position, 0.0, True, False, {"learned": False}
        self.position += 1
        done = self.position == HORIZON
        return self.position, 1.0, done, False, {"learned": done}


class Episodes(BaseCallback):
    """Counts episodes (resets) and records the first that reproduced all H steps."""

    def __init__(self):
        super().__init__()
        self.episodes = 0
        self.learned_at = None

    def _on_step(self):
        for done, info in zip(self.locals["dones"], self.locals["infos"]):
            if done:
                self.episodes += 1
                if info.get("learned") and self.learned_at is None:
                    self.learned_at = self.episodes
        return True


class StopWhenLearned(Episodes):
    def _on_step(self):
        super()._on_step()
        return self.learned_at is None


def ppo_settings(name):
    return {} if name == "default" else ppo_like_ours(torch)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--settings", choices=("default", "ours"), default="default")
    parser.add_argument("--timesteps", type=int, default=100_000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--seeds", type=int, default=1)
    parser.add_argument("--until-learned", action="store_true")
    args = parser.parse_args()
    torch.set_num_threads(1)  # our learner is single-threaded too
    print(f"sb3 ppo: stable-baselines3 {stable_baselines3.__version__}, torch {torch.__version__}, "
          f"settings {args.settings}: {ppo_settings(args.settings)}")
    total_steps = total_cpu = total_wall = 0.0
    for seed in range(args.seed, args.seed + args.seeds):
        model = PPO("MlpPolicy", Chain(seed), seed=seed, device="cpu", verbose=0, **ppo_settings(args.settings))
        callback = StopWhenLearned() if args.until_learned else Episodes()
        cpu, wall = time.process_time(), time.perf_counter()
        model.learn(total_timesteps=args.timesteps, callback=callback)
        cpu, wall = time.process_time() - cpu, time.perf_counter() - wall
        steps = model.num_timesteps
        total_steps, total_cpu, total_wall = total_steps + steps, total_cpu + cpu, total_wall + wall
        print(f"sb3 ppo: seed {seed}, {steps} env steps, {callback.episodes} episodes, "
              f"learned at episode {callback.learned_at}; {steps / cpu:.0f} steps per CPU second, "
              f"{steps / wall:.0f} per wall second ({cpu:.1f} s CPU, {wall:.1f} s wall)", flush=True)
    print(f"sb3 ppo: all runs, {total_steps:.0f} env steps, {total_steps / total_cpu:.0f} steps per CPU second, "
          f"{total_steps / total_wall:.0f} per wall second ({total_cpu:.1f} s CPU, {total_wall:.1f} s wall)")


if __name__ == "__main__":
    main()
