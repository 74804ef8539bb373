# The continuous part of plots: environments with bounded real actions, the
# demonstration format with a tolerance, the episode runner and its oracle,
# the Box2D arm and the NLopt COBYLA learners. Box2D and NLopt are private
# dependencies of the library; cmake/plotsConfig.cmake.in finds them again for
# users of the static library.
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

target_sources(plots PRIVATE
  arm.cpp
  cobyla.cpp
  demonstration.cpp
  environment.cpp
  figure.cpp
  runner.cpp)
target_link_libraries(plots PRIVATE box2d::box2d ${plots_nlopt_target})

# The figure script: from the source tree, or where `install` puts it.
set(plots_plot_script_install "${CMAKE_INSTALL_FULL_DATADIR}/plots/scripts/plot_arm.py")
set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/figure.cpp TARGET_DIRECTORY plots APPEND PROPERTY COMPILE_DEFINITIONS
  PLOTS_SOURCE_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/plot_arm.py"
  PLOTS_INSTALL_PLOT_SCRIPT="${plots_plot_script_install}")
install(FILES ${PROJECT_SOURCE_DIR}/scripts/plot_arm.py DESTINATION ${CMAKE_INSTALL_DATADIR}/plots/scripts)

plots_add_registrar(register_arm_environment)
plots_add_registrar(register_cobyla_learners)
