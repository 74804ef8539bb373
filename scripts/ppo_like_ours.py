"""Stable-Baselines3 PPO settings that do the work per step our `pg` does
(docs/baselines.md, "The learner"), for scripts/reference_crosscheck.py and
scripts/sb3_ppo_speed.py: one tanh layer of 64 units for the policy and one
for the critic (SB3's default is two of each), 4 epochs in minibatches of 64
(SB3: 10), learning_rate=1e-3, ent_coef=0.1 (SB3: 0), gamma 0.99, GAE lambda
0.95, clip 0.2, gradients clipped to norm 0.5, advantages not normalised
(SB3 normalises them). A rollout of n_steps=128 stands for our update every
8 episodes; SB3's default 2,048 steps is hundreds of episodes here (an
episode that ends at the first wrong step is short while the policy is
poor), so its first update comes after ~1,600 episodes on the 20-step chain.
"""


def ppo_like_ours(torch):
    """The keyword arguments for stable_baselines3.PPO (torch: the module)."""
    return {"n_steps": 128, "batch_size": 64, "n_epochs": 4, "learning_rate": 1e-3, "ent_coef": 0.1,
            "gamma": 0.99, "gae_lambda": 0.95, "clip_range": 0.2, "max_grad_norm": 0.5,
            "normalize_advantage": False,
            "policy_kwargs": {"net_arch": {"pi": [64], "vf": [64]}, "activation_fn": torch.nn.Tanh}}
