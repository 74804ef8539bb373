# plots::testing: the agent contract checks and learning targets of
# plots/testing.h, a library of its own over the core so that the core never
# depends on its tests' machinery, installed so that a user's agent or
# simulator is held to the same checks as the built-in ones.
add_library(plots_testing ${plots_library_type} agent_contract.cpp learning_targets.cpp)
add_library(plots::testing ALIAS plots_testing)
plots_compiled_part(plots_testing)
target_link_libraries(plots_testing PUBLIC plots)
set_target_properties(plots_testing PROPERTIES
  EXPORT_NAME testing
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  INSTALL_RPATH "$ORIGIN")
