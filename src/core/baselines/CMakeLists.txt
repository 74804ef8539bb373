# The paper's tabular model-based baselines, RMax+ and UCB+ (agents `rmax`, `ucb`).
target_sources(plots PRIVATE baselines.cpp)
plots_add_registrar(register_tabular_baselines)
