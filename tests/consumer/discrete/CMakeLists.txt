# A tiny user project: builds against an installed plots with find_package,
# defines its own environment through the public headers, checks it, and
# learns a demo. It asks for the core alone, so the test configures it where
# Box2D and NLopt cannot be found (CMAKE_DISABLE_FIND_PACKAGE_box2d/NLopt).
cmake_minimum_required(VERSION 3.20)
project(plots_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(plots 0.1 REQUIRED)
if(TARGET plots::continuous)
  message(FATAL_ERROR "find_package(plots) without COMPONENTS continuous defined plots::continuous")
endif()
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE plots::plots)
