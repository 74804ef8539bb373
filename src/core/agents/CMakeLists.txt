# The structure-exploiting agents, a layer over the runner.

# The pieces PLOTS-Sketch and the plan-search agents are built from and their
# tests check on their own: the plan's repeat index, and the fitting of a
# sketch's alignment and segment lengths. Machinery: not exported.
plots_add_layer(plots_agent_parts
  SOURCES plan_repeats.cpp sketch_alignment.cpp sketch_lengths.cpp
  DEPENDS plots_runner
  INTO plots)

# BPS (the plan search of plots/plan_search.h); PLOTS-Sketch (the alignment
# pieces above, the evidence rules, the hypothesis set and the agent);
# PLOTS-NoSketch; the oracle; PLOTS-Sketch exactly as the paper publishes it
# (the paper's row of Table 1); PLOTS-Auto (every source above plus the
# simulator's earlier answers, arbitrated by their hit rates in the run).
plots_add_layer(plots_agents
  SOURCES
    bps.cpp
    sketch_evidence.cpp
    sketch_hypotheses.cpp
    sketch.cpp
    nosketch.cpp
    oracle.cpp
    sketch_paper.cpp
    auto.cpp
  DEPENDS plots_runner plots_agent_parts
  INTO plots)
plots_add_registrar(register_bps_agent)
plots_add_registrar(register_sketch_agent)
plots_add_registrar(register_nosketch_agent)
plots_add_registrar(register_oracle_agent)
plots_add_registrar(register_sketch_paper_agent)
plots_add_registrar(register_auto_agent)
