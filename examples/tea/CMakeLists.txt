# The tea example plugin, built against an installed plots:
#   cmake -S examples/tea -B build-tea -DCMAKE_PREFIX_PATH=/where/plots/is/installed
#   cmake --build build-tea
#   plots-run --plugin build-tea/libtea.so --env tea --agent sketch
cmake_minimum_required(VERSION 3.20)
project(plots_tea_plugin LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(plots 0.1 REQUIRED)

# A MODULE library is what dlopen() loads: libtea.so.
add_library(tea MODULE tea.cpp)
target_link_libraries(tea PRIVATE plots::plots)

# The plugin finds its demonstration beside itself.
configure_file(tea.json ${CMAKE_CURRENT_BINARY_DIR}/tea.json COPYONLY)

# The project's own checks on tea (plots::testing), as a user runs them on
# their simulator: `build-tea/tea_check build-tea/libtea.so`.
add_executable(tea_check tea_check.cpp)
target_link_libraries(tea_check PRIVATE plots::plots plots::testing)
