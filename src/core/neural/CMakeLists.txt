# The neural-network machinery of the policy-gradient baselines (gail, pg,
# modular): one-hot inputs, the MLP and its gradients, Adam, the losses, the
# actor-critic learner and GAIL's discriminator. No agents live here, and it
# needs nothing of plots but its errors and random numbers; machinery: not
# exported (its tests and benchmarks link this layer itself).
plots_add_layer(plots_neural
  SOURCES
    actor_critic.cpp
    adam.cpp
    discriminator.cpp
    losses.cpp
    mlp.cpp
    one_hot.cpp
  INTO plots)
