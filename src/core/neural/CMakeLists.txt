# The neural-network machinery of the policy-gradient baselines (gail, pg,
# modular): one-hot inputs, the MLP and its gradients, Adam, the losses, the
# actor-critic learner and GAIL's discriminator. No agents live here.
target_sources(plots PRIVATE
  actor_critic.cpp
  adam.cpp
  discriminator.cpp
  losses.cpp
  mlp.cpp
  one_hot.cpp)
