target_sources(plots PRIVATE piano.cpp)
plots_add_registrar(register_piano)
