# The paper's baselines. Tabular model-based: RMax+ and UCB+ (agents `rmax`,
# `ucb`) and our RMax+ with a refined state key (`rmax-history`). Policy
# gradient, on the learner in src/core/neural/: Policy Gradient and GAIL
# (`pg`, `gail`), Modular (`modular`).
target_sources(plots PRIVATE
  tabular.cpp
  modular.cpp
  policy_gradient.cpp
  policy_learning.cpp)
plots_add_registrar(register_tabular_baselines)
plots_add_registrar(register_policy_gradient_baselines)
plots_add_registrar(register_modular_baseline)
