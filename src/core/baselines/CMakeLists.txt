# The paper's baselines. Tabular model-based: RMax+ and UCB+ (agents `rmax`,
# `ucb`). Policy gradient, on the learner in src/core/neural/: Policy
# Gradient and GAIL (`pg`, `gail`), Modular (`modular`).
target_sources(plots PRIVATE
  modular.cpp
  policy_gradient.cpp
  policy_learning.cpp
  tabular_agent.cpp)
plots_add_registrar(register_tabular_baselines)
plots_add_registrar(register_policy_gradient_baselines)
plots_add_registrar(register_modular_baseline)
