# A tiny user project: builds against an installed plots with find_package,
# defines its own environment through the public headers and learns a demo.
cmake_minimum_required(VERSION 3.20)
project(plots_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(plots REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE plots::plots)
