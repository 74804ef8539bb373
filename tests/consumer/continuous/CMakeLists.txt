# A user project asking for the continuous component too: its own
# continuous environment, learned with the registered COBYLA agent.
cmake_minimum_required(VERSION 3.20)
project(plots_continuous_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(plots 0.1 REQUIRED COMPONENTS continuous)
add_executable(continuous_consumer continuous_consumer.cpp)
target_link_libraries(continuous_consumer PRIVATE plots::continuous)
