cmake_minimum_required(VERSION 3.20)
project(plots VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Procedure learning from observation (PLOTS, AAMAS 2019)")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PLOTS_BUILD_TESTS "Build the test suite" ON)
option(PLOTS_BUILD_BENCHMARKS "Build the Google Benchmark wall-clock benchmarks" ON)
option(PLOTS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.2 REQUIRED)
find_package(CLI11 REQUIRED)

if(PLOTS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings for our own targets only (not for consumers of the package).
function(plots_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
endfunction()

# --- the library ------------------------------------------------------------
# Components (core agents, domains, the continuous part) add their sources to
# `plots` from their own folders and register themselves with
# plots_add_registrar(FUNCTION): FUNCTION is `void FUNCTION(plots::Registry&)`
# in namespace plots::registrars. The built-in registry is generated from that
# list, so a new domain is a new folder, not an edit to a central switch.
add_library(plots)
add_library(plots::plots ALIAS plots)
plots_warnings(plots)
target_include_directories(plots PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(plots PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(plots PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
set(PLOTS_INSTALL_DATA_DIR "${CMAKE_INSTALL_FULL_DATADIR}/plots/data")
target_compile_definitions(plots PRIVATE
  PLOTS_SOURCE_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  PLOTS_INSTALL_DATA_DIR="${PLOTS_INSTALL_DATA_DIR}")
set_target_properties(plots PROPERTIES POSITION_INDEPENDENT_CODE ON)

set_property(GLOBAL PROPERTY PLOTS_REGISTRARS "")
function(plots_add_registrar name)
  set_property(GLOBAL APPEND PROPERTY PLOTS_REGISTRARS ${name})
endfunction()

add_subdirectory(src/core)
file(GLOB plots_domain_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/domains/*)
foreach(dir IN LISTS plots_domain_dirs)
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/continuous/CMakeLists.txt)
  add_subdirectory(src/continuous)
endif()

get_property(plots_registrars GLOBAL PROPERTY PLOTS_REGISTRARS)
list(SORT plots_registrars)
set(PLOTS_REGISTRAR_DECLARATIONS "")
set(PLOTS_REGISTRAR_CALLS "")
foreach(fn IN LISTS plots_registrars)
  string(APPEND PLOTS_REGISTRAR_DECLARATIONS "void ${fn}(Registry& registry);\n")
  string(APPEND PLOTS_REGISTRAR_CALLS "    registrars::${fn}(registry);\n")
endforeach()
configure_file(src/core/builtin_registry.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/builtin_registry.cpp @ONLY)
target_sources(plots PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated/builtin_registry.cpp)

# --- tools, tests, benchmarks ----------------------------------------------
add_subdirectory(apps)

if(PLOTS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(PLOTS_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# --- install and package config --------------------------------------------
install(TARGETS plots EXPORT plotsTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/plots DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/plots/data)
install(EXPORT plotsTargets NAMESPACE plots:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/plots)

include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/plotsConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/plotsConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/plots)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/plotsConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/plotsConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/plotsConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/plots)
