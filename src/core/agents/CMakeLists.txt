target_sources(plots PRIVATE bps.cpp)
plots_add_registrar(register_bps_agent)
