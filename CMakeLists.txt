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
option(PLOTS_FUZZ "Build the libFuzzer harnesses of tests/fuzzing/ (clang only; see tests/fuzzing/run.sh)" OFF)
# Shared, so that a plugin and the tool that loads it share one copy of the
# library (and so one registry); static builds cannot load plugins.
option(PLOTS_SHARED_LIBS "Build plots and plots_continuous as shared libraries" ON)
option(PLOTS_BUILD_APPS "Build the command-line tools (plots-run, plots-demos, plots-bench)" ON)
# The Python package (python/): scikit-build-core builds it (`pip install .`),
# and then this project is a wheel: the libraries, the extension module and
# the data, none of the tools, tests or C++ development files.
# pyproject.toml sets PLOTS_BUILD_PYTHON on and the tools, tests and
# benchmarks off, so the wheel needs none of their dependencies (CLI11,
# Catch2, Google Benchmark).
option(PLOTS_BUILD_PYTHON "Build the Python extension module plots._core (python/)" OFF)
if(SKBUILD)
  if(NOT PLOTS_SHARED_LIBS)
    message(FATAL_ERROR "the Python package needs PLOTS_SHARED_LIBS: a plugin and the module share one library")
  endif()
endif()

include(GNUInstallDirs)
# Before any target: PLOTS_BUILD_PROGRESS wraps the compiler launcher.
include(cmake/build_progress.cmake)

# Every library plots builds against, with the Debian package that has it
# (scripts/setup.sh installs them all). CLI11 only for the command-line
# tools (apps/, and bench/'s plots-scale).
include(cmake/plots_require.cmake)
plots_require(Eigen3 libeigen3-dev 3.3 NO_MODULE)
plots_require(nlohmann_json nlohmann-json3-dev 3.2)
# For the continuous library (src/continuous/, src/domains/arm/), found here
# so that a missing one is reported like the others.
plots_require(box2d libbox2d-dev 2.4 CONFIG)
plots_require(NLopt libnlopt-cxx-dev 2.6 CONFIG)
if(PLOTS_BUILD_APPS OR PLOTS_BUILD_BENCHMARKS)
  plots_require(CLI11 libcli11-dev)
endif()

if(PLOTS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
  # The code and its tests ask __SANITIZE_ADDRESS__ whether ASan is on, to
  # leave out what cannot work under it (the memory limit, whose address
  # space ASan's shadow needs; counting malloc calls). gcc defines it; clang
  # before 15 only answers __has_feature(address_sanitizer), so define it.
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS -fsanitize=address)
  set(CMAKE_REQUIRED_LINK_OPTIONS -fsanitize=address)
  check_cxx_source_compiles("#ifndef __SANITIZE_ADDRESS__\n#error\n#endif\nint main() { return 0; }"
                            PLOTS_COMPILER_DEFINES_SANITIZE_ADDRESS)
  unset(CMAKE_REQUIRED_FLAGS)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
  if(NOT PLOTS_COMPILER_DEFINES_SANITIZE_ADDRESS)
    add_compile_definitions(__SANITIZE_ADDRESS__=1)
  endif()
endif()
if(PLOTS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PLOTS_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage instrumentation for libFuzzer in everything; each harness links
  # libFuzzer's main itself (tests/fuzzing/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Warnings for our own targets only (not for consumers of the package).
function(plots_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
endfunction()

# Installed programs and libraries find each other relative to themselves, so
# an install tree still runs after it is moved.
file(RELATIVE_PATH plots_bin_to_lib "/prefix/${CMAKE_INSTALL_BINDIR}" "/prefix/${CMAKE_INSTALL_LIBDIR}")
file(RELATIVE_PATH plots_lib_to_share "/prefix/${CMAKE_INSTALL_LIBDIR}" "/prefix/${CMAKE_INSTALL_DATADIR}/plots")
file(RELATIVE_PATH plots_bin_to_share "/prefix/${CMAKE_INSTALL_BINDIR}" "/prefix/${CMAKE_INSTALL_DATADIR}/plots")
set(PLOTS_TOOL_INSTALL_RPATH "$ORIGIN/${plots_bin_to_lib}")

# --- the libraries ------------------------------------------------------------
# plots (plots::plots), the one library users link, is assembled from layers.
# Each layer is an object library of its own whose links name what it builds
# on, so the build shows the dependencies and a layer cannot reach upwards:
#   plots_detail     src/detail/: the implementation's private helpers (JSON
#                    fields, SHA-256, run bookkeeping, the demonstration
#                    format's shared parts); compiled into each library that
#                    uses them (plots and plots_continuous), exported by none.
#   plots_runner     src/core/*.cpp: the episode runner and the formats
#                    (demonstrations, plan files, run reports, parameters,
#                    data files), the registry, plugins, conformance checks,
#                    isolation. It depends on no layer below.
#   plots_agents     src/core/agents/: PLOTS and BPS, over the runner.
#   plots_neural     src/core/neural/: the networks the policy-gradient
#                    baselines learn with.
#   plots_baselines  src/core/baselines/: over the runner and the networks.
#   plots_benchmark  src/core/benchmark/: jobs, pools and reports, over the runner.
# The discrete domains (src/domains/*) and the generated list of built-in
# entries, where the layers meet, are compiled into plots itself.
# plots_continuous (plots::continuous): src/continuous/ (environments with real
# actions, their runner and agents) and the continuous domains (src/domains/arm/),
# on top of plots; Box2D and NLopt are its private dependencies.
#
# Symbols are hidden unless declared PLOTS_API (plots/export.h): what a
# library exports is its public headers' API, nothing of its machinery.
#
# Components add their sources from their own folders and register themselves
# with plots_add_registrar(FUNCTION) (core and discrete) or
# plots_add_continuous_registrar(FUNCTION): FUNCTION is
# `void FUNCTION(plots::Registry&)` in namespace plots::registrars. Each
# library's list of built-in entries is generated from those calls, so a new
# domain is a new folder, not an edit to a central switch.
if(PLOTS_SHARED_LIBS)
  set(plots_library_type SHARED)
else()
  set(plots_library_type STATIC)
endif()

# What every compiled part of the libraries shares: warnings, position
# independent code (the objects end up in a shared library), hidden symbols,
# the public headers and the private ones of src/.
function(plots_compiled_part target)
  plots_warnings(${target})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  set_target_properties(${target} PROPERTIES
    POSITION_INDEPENDENT_CODE ON
    CXX_VISIBILITY_PRESET hidden)
endfunction()

# plots_add_layer(NAME SOURCES file... [DEPENDS target...] INTO library...):
# an object library of SOURCES, built on DEPENDS (its usage requirements; an
# object library has no link step of its own), whose objects are compiled
# into each library of INTO. Link dependencies of its own (a system library)
# go on those libraries.
function(plots_add_layer name)
  cmake_parse_arguments(PARSE_ARGV 1 layer "" "" "SOURCES;DEPENDS;INTO")
  add_library(${name} OBJECT ${layer_SOURCES})
  plots_compiled_part(${name})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(${name} PUBLIC Eigen3::Eigen ${layer_DEPENDS} PRIVATE nlohmann_json::nlohmann_json)
  foreach(library IN LISTS layer_INTO)
    target_sources(${library} PRIVATE $<TARGET_OBJECTS:${name}>)
  endforeach()
endfunction()

add_library(plots ${plots_library_type})
add_library(plots::plots ALIAS plots)
add_library(plots_continuous ${plots_library_type})
add_library(plots::continuous ALIAS plots_continuous)
foreach(library plots plots_continuous)
  plots_compiled_part(${library})
  set_target_properties(${library} PROPERTIES
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  if(SKBUILD)
    # A wheel cannot hold symbolic links: one file per library, named by its
    # soname, which is also what a plugin built elsewhere asks the loader for
    # (and so gets the copy the module already loaded: one registry).
    set_target_properties(${library} PROPERTIES VERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  endif()
endforeach()
target_include_directories(plots PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(plots PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
target_link_libraries(plots_continuous PUBLIC plots PRIVATE nlohmann_json::nlohmann_json)
set_target_properties(plots_continuous PROPERTIES EXPORT_NAME continuous INSTALL_RPATH "$ORIGIN")

# Where the library finds its data and scripts: once installed, in the share
# folder beside the file holding its code (the library, or for a static
# build the program), wherever the tree was moved; while it runs from this
# build tree, in the source tree.
if(SKBUILD)
  set(plots_code_to_share share/plots)  # site-packages/plots/share/plots, beside the library
elseif(PLOTS_SHARED_LIBS)
  set(plots_code_to_share ${plots_lib_to_share})
else()
  set(plots_code_to_share ${plots_bin_to_share})
endif()
set(plots_data_location_definitions
  PLOTS_SHARED_LIBS=$<BOOL:${PLOTS_SHARED_LIBS}>
  PLOTS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  PLOTS_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  PLOTS_CODE_TO_SHARE="${plots_code_to_share}")  # read by src/core/data_files.cpp

set_property(GLOBAL PROPERTY PLOTS_REGISTRARS "")
set_property(GLOBAL PROPERTY PLOTS_CONTINUOUS_REGISTRARS "")
function(plots_add_registrar name)
  set_property(GLOBAL APPEND PROPERTY PLOTS_REGISTRARS ${name})
endfunction()
function(plots_add_continuous_registrar name)
  set_property(GLOBAL APPEND PROPERTY PLOTS_CONTINUOUS_REGISTRARS ${name})
endfunction()

add_subdirectory(src/detail)
add_subdirectory(src/core)
add_subdirectory(src/continuous)
add_subdirectory(src/testing)
if(SKBUILD)
  # plots.testing's library, one file named by its soname like the others.
  set_target_properties(plots_testing PROPERTIES VERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
endif()
file(GLOB plots_domain_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/domains/*)
foreach(dir IN LISTS plots_domain_dirs)
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# One generated list of registrar calls per library.
function(plots_generate_builtin_list property template output library)
  get_property(registrars GLOBAL PROPERTY ${property})
  list(SORT registrars)
  set(PLOTS_REGISTRAR_DECLARATIONS "")
  set(PLOTS_REGISTRAR_CALLS "")
  foreach(fn IN LISTS registrars)
    string(APPEND PLOTS_REGISTRAR_DECLARATIONS "void ${fn}(Registry& registry);\n")
    string(APPEND PLOTS_REGISTRAR_CALLS "  registrars::${fn}(registry);\n")
  endforeach()
  configure_file(${template} ${CMAKE_CURRENT_BINARY_DIR}/generated/${output} @ONLY)
  target_sources(${library} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated/${output})
endfunction()
plots_generate_builtin_list(PLOTS_REGISTRARS src/core/builtin_entries.cpp.in builtin_entries.cpp plots)
plots_generate_builtin_list(PLOTS_CONTINUOUS_REGISTRARS src/continuous/continuous_builtin_entries.cpp.in
                            continuous_builtin_entries.cpp plots_continuous)

# The version and the commit built, for the provenance of every result: the
# commit is read at every build (cmake/plots_git_commit.cmake says why), and
# once here so that version.cpp exists before the first build.
find_package(Git QUIET)
set(plots_version_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/version.cpp)
set(plots_git_commit_command ${CMAKE_COMMAND}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DTEMPLATE=${CMAKE_CURRENT_SOURCE_DIR}/src/core/version.cpp.in
    -DOUTPUT=${plots_version_cpp} -DPROJECT_VERSION=${PROJECT_VERSION} -DGIT_EXECUTABLE=${GIT_EXECUTABLE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/plots_git_commit.cmake)
execute_process(COMMAND ${plots_git_commit_command})
add_custom_target(plots_git_commit COMMAND ${plots_git_commit_command} BYPRODUCTS ${plots_version_cpp} VERBATIM)
target_sources(plots PRIVATE ${plots_version_cpp})
add_dependencies(plots plots_git_commit)

# --- tools, tests, benchmarks ----------------------------------------------
if(PLOTS_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(PLOTS_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(PLOTS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(PLOTS_FUZZ)
  add_subdirectory(tests/fuzzing)
endif()

if(PLOTS_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# --- install and package config --------------------------------------------
if(SKBUILD)
  # The wheel: site-packages/plots/ holds the libraries beside the module
  # (which finds them through its RPATH $ORIGIN) and share/plots/data.
  install(TARGETS plots plots_continuous plots_testing LIBRARY DESTINATION plots NAMELINK_SKIP)
  install(DIRECTORY data/ DESTINATION plots/share/plots/data)
  return()
endif()
# Two export sets: find_package(plots) loads the core alone, and the
# continuous component (with its dependencies) only when asked for.
install(TARGETS plots plots_testing EXPORT plotsTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS plots_continuous EXPORT plotsContinuousTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/plots DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/plots/data)
install(PROGRAMS scripts/plot_curves.py scripts/plot_arm.py DESTINATION ${CMAKE_INSTALL_DATADIR}/plots/scripts)
install(EXPORT plotsTargets NAMESPACE plots:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/plots)
install(EXPORT plotsContinuousTargets NAMESPACE plots:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/plots)

include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/plotsConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/plotsConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/plots)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/plotsConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/plotsConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/plotsConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/plots)
