target_sources(plots PRIVATE cpr.cpp)
plots_add_registrar(register_cpr)
