"""Stable-Baselines3 PPO on the Gymnasium environment plots/Gem-v0.

An episode replays Gem's demonstrated procedure: reward 1 for every step
that reproduces the demonstrated observation, the episode ends at the first
one that does not (docs/python.md). PPO sees only observations and rewards,
as plots' own agents see only observations: the reward sum of a policy is
the prefix of the procedure it reproduces, at most H.

    scripts/setup_python.sh --with-sb3          # .venv-sb3: torch, gymnasium 0.29, SB3
    .venv-sb3/bin/python examples/python/ppo_gem.py --timesteps 4096

Prints one JSON object: the budget, the matched prefix of the trained
policy's deterministic rollout, the mean over random-policy episodes, and
the episodes plots.learn needs with bps for the whole procedure.
"""

import argparse
import json
import time

import gymnasium
import numpy as np
from stable_baselines3 import PPO

import plots


def matched_prefix(env, act):
    """Runs one episode with `act(observation)`; returns its reward sum."""
    observation, _ = env.reset(seed=0)
    total, done = 0.0, False
    while not done:
        observation, reward, terminated, truncated, _ = env.step(act(observation))
        total += reward
        done = terminated or truncated
    return total


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--timesteps", type=int, default=4096, help="PPO's training budget in environment steps")
    parser.add_argument("--seed", type=int, default=1)
    arguments = parser.parse_args()

    env = gymnasium.make("plots/Gem-v0")
    horizon = env.unwrapped.demonstration.horizon
    started = time.perf_counter()
    model = PPO("MlpPolicy", env, n_steps=256, batch_size=64, seed=arguments.seed, device="cpu", verbose=0)
    model.learn(total_timesteps=arguments.timesteps)
    train_seconds = time.perf_counter() - started
    training_episodes = env.unwrapped.episodes  # resets PPO's rollouts made

    trained = matched_prefix(env, lambda observation: int(model.predict(observation, deterministic=True)[0]))
    env.action_space.seed(arguments.seed)
    random_mean = float(np.mean([matched_prefix(env, lambda _: env.action_space.sample()) for _ in range(50)]))
    bps = plots.learn("gem", agent="bps", seed=arguments.seed)
    print(json.dumps({
        "environment": "plots/Gem-v0", "horizon": horizon, "timesteps": arguments.timesteps,
        "ppo_episodes": training_episodes, "ppo_matched_prefix": trained,
        "random_mean_matched_prefix": random_mean, "train_seconds": round(train_seconds, 2),
        "bps_episodes": bps.episodes, "bps_learned": bps.learned,
    }))


if __name__ == "__main__":
    main()
