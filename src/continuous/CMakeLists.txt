# The continuous module (plots::continuous): environments with bounded real
# actions, the demonstration format with a tolerance, the episode runner and
# its oracle, the module's registry section, and its agents (agents/). Its
# domains live beside the discrete ones (src/domains/arm/). Box2D (for the
# arm) and NLopt (for COBYLA) are private dependencies of this library only;
# cmake/plotsConfig.cmake.in finds them again for users of a static build.
find_package(box2d 2.4 REQUIRED CONFIG)
find_package(NLopt 2.6 REQUIRED CONFIG)
# Debian ships two NLopt configs, for libnlopt (NLopt::nlopt) and libnlopt-cxx
# (NLopt::nlopt_cxx); nlopt.hpp is a header-only wrapper of the C API that
# either library provides, so take whichever find_package found.
if(TARGET NLopt::nlopt_cxx)
  set(plots_nlopt_target NLopt::nlopt_cxx)
elseif(TARGET NLopt::nlopt)
  set(plots_nlopt_target NLopt::nlopt)
else()
  message(FATAL_ERROR "NLopt was found but defines neither NLopt::nlopt_cxx nor NLopt::nlopt")
endif()
target_link_libraries(plots_continuous PRIVATE ${plots_nlopt_target})

target_sources(plots_continuous PRIVATE
  conformance.cpp
  demonstration.cpp
  environment.cpp
  figure.cpp
  plan_file.cpp
  kind.cpp
  registry.cpp
  runner.cpp)

target_sources(plots_continuous PRIVATE agents/cobyla.cpp)
plots_add_continuous_registrar(register_cobyla_agents)
