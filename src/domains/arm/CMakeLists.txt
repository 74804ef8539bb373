# The Box2D arm: a continuous domain, so it builds into plots::continuous.
find_package(box2d 2.4 REQUIRED CONFIG)
target_sources(plots_continuous PRIVATE arm.cpp)
target_link_libraries(plots_continuous PRIVATE box2d::box2d)
plots_add_continuous_registrar(register_arm_environment)
