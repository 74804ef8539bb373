target_sources(plots PRIVATE craft_world.cpp craft_files.cpp craft_registry.cpp)
plots_add_registrar(register_craft_world)
