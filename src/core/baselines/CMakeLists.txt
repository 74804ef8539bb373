# The paper's baselines, a layer over the runner. Tabular model-based: RMax+
# and UCB+ (agents `rmax`, `ucb`) and our RMax+ with a refined state key
# (`rmax-history`). Policy gradient, on the networks of src/core/neural/:
# Policy Gradient and GAIL (`pg`, `gail`), Modular (`modular`).
plots_add_layer(plots_baselines
  SOURCES
    tabular.cpp
    modular.cpp
    policy_gradient.cpp
    policy_learning.cpp
  DEPENDS plots_runner plots_neural
  INTO plots)
plots_add_registrar(register_tabular_baselines)
plots_add_registrar(register_policy_gradient_baselines)
plots_add_registrar(register_modular_baseline)
