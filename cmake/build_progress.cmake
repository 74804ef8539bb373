# PLOTS_BUILD_PROGRESS: short progress lines on the controlling terminal
# while the tree builds (cmake/build_progress.sh says why and how), for
# `pip install .`, which shows none of the build's output without -v.
# Included before any target is made: the compiler launcher a target gets
# is the value of CMAKE_<LANG>_COMPILER_LAUNCHER when it is created. A
# launcher the user gave (a variable or the environment variable, ccache
# say) still runs, after this one.
option(PLOTS_BUILD_PROGRESS "Write progress lines (configured, N of M compiled) to the controlling terminal, if any" OFF)

if(PLOTS_BUILD_PROGRESS)
  find_program(PLOTS_PROGRESS_SHELL sh REQUIRED)
  set(plots_progress_state ${CMAKE_BINARY_DIR}/build_progress)
  file(MAKE_DIRECTORY ${plots_progress_state})
  set(plots_progress_launcher ${PLOTS_PROGRESS_SHELL} ${CMAKE_CURRENT_LIST_DIR}/build_progress.sh)
  foreach(language C CXX)
    set(user_launcher "${CMAKE_${language}_COMPILER_LAUNCHER}")
    if(NOT user_launcher AND DEFINED ENV{CMAKE_${language}_COMPILER_LAUNCHER})
      set(user_launcher "$ENV{CMAKE_${language}_COMPILER_LAUNCHER}")
    endif()
    set(CMAKE_${language}_COMPILER_LAUNCHER
        ${plots_progress_launcher} compile ${plots_progress_state} ${CMAKE_SOURCE_DIR} ${user_launcher})
  endforeach()

  # The files the build tree compiles: every C and C++ source of the targets
  # the default build makes and of those they link (built although excluded
  # from "all", as nanobind's library is), in every directory.
  function(plots_collect_targets directory)
    get_property(targets DIRECTORY ${directory} PROPERTY BUILDSYSTEM_TARGETS)
    set_property(GLOBAL APPEND PROPERTY PLOTS_PROGRESS_ALL_TARGETS ${targets})
    get_property(subdirectories DIRECTORY ${directory} PROPERTY SUBDIRECTORIES)
    foreach(subdirectory IN LISTS subdirectories)
      plots_collect_targets(${subdirectory})
    endforeach()
  endfunction()

  function(plots_count_compiled_sources out)
    plots_collect_targets(${CMAKE_SOURCE_DIR})
    get_property(all_targets GLOBAL PROPERTY PLOTS_PROGRESS_ALL_TARGETS)
    set(pending "")
    foreach(target IN LISTS all_targets)
      get_target_property(excluded ${target} EXCLUDE_FROM_ALL)
      if(NOT excluded)
        list(APPEND pending ${target})
      endif()
    endforeach()
    set(built "")
    while(pending)
      list(POP_FRONT pending target)
      if(target IN_LIST built)
        continue()
      endif()
      list(APPEND built ${target})
      get_target_property(linked ${target} LINK_LIBRARIES)
      foreach(item IN LISTS linked)
        string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" item "${item}")
        if(TARGET "${item}")
          get_target_property(aliased "${item}" ALIASED_TARGET)
          if(aliased)
            set(item ${aliased})
          endif()
          list(APPEND pending ${item})
        endif()
      endforeach()
    endwhile()
    set(count 0)
    foreach(target IN LISTS built)
      get_target_property(type ${target} TYPE)
      if(NOT type MATCHES "^(STATIC_LIBRARY|SHARED_LIBRARY|MODULE_LIBRARY|OBJECT_LIBRARY|EXECUTABLE)$")
        continue()
      endif()
      get_target_property(sources ${target} SOURCES)
      foreach(source IN LISTS sources)
        if(source MATCHES "\\.(c|cc|cpp|cxx)$" AND NOT source MATCHES "^\\$<")
          math(EXPR count "${count} + 1")
        endif()
      endforeach()
    endforeach()
    set(${out} ${count} PARENT_SCOPE)
  endfunction()

  # At the end of the configure step, once every target exists.
  function(plots_build_progress_configured)
    plots_count_compiled_sources(total)
    file(WRITE ${plots_progress_state}/total "${total}")
    execute_process(COMMAND ${plots_progress_launcher} configured ${plots_progress_state}
                            "configured; building (${total} files to compile in a fresh build tree)")
  endfunction()
  cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL plots_build_progress_configured)
endif()
