# The paper's tabular model-based baselines RMax+ and UCB+ (agents `rmax`, `ucb`) and our
# RMax+ with a refined state key (`rmax-history`).
target_sources(plots PRIVATE baselines.cpp)
plots_add_registrar(register_tabular_baselines)
