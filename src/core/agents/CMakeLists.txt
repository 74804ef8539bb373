target_sources(plots PRIVATE bps.cpp)
plots_add_registrar(register_bps_agent)

# The structure-exploiting agents: PLOTS-Sketch, PLOTS-NoSketch, BPSOSA.
# PLOTS-Sketch is four pieces: alignment fitting, the evidence rules, the
# hypothesis set (the tracker) and the agent.
target_sources(plots PRIVATE
  plan_repeats.cpp
  sketch_alignment.cpp
  sketch_lengths.cpp
  sketch_evidence.cpp
  sketch_hypotheses.cpp
  sketch.cpp
  nosketch.cpp
  oracle.cpp)
plots_add_registrar(register_sketch_agent)
plots_add_registrar(register_nosketch_agent)
plots_add_registrar(register_oracle_agent)

# PLOTS-Sketch exactly as the paper publishes it: the paper's row of Table 1.
target_sources(plots PRIVATE sketch_paper.cpp)
plots_add_registrar(register_sketch_paper_agent)

# PLOTS-Auto: every source above plus the simulator's earlier
# answers, arbitrated by their hit rates in the run.
target_sources(plots PRIVATE auto.cpp)
plots_add_registrar(register_auto_agent)
