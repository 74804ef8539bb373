# Helpers for the consumer tests (cmake -P scripts): install plots, build a
# project against the installed package, run a program and check its exit
# code and output. Programs run without PLOTS_DATA_DIR and PLOTS_SCRIPTS_DIR,
# so they find their data the way an installed tool must.

# install_plots(BUILD_DIR PREFIX)
function(install_plots build_dir prefix)
  file(REMOVE_RECURSE ${prefix})
  execute_process(COMMAND ${CMAKE_COMMAND} --install ${build_dir} --prefix ${prefix}
                  RESULT_VARIABLE rc OUTPUT_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "installing plots into ${prefix} failed (${rc})")
  endif()
endfunction()

# build_against(SOURCE_DIR BUILD_DIR PREFIX [extra configure arguments...])
function(build_against source_dir build_dir prefix)
  file(REMOVE_RECURSE ${build_dir})
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${source_dir} -B ${build_dir} -G ${GENERATOR}
                          -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release ${ARGN}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "configuring ${source_dir} against ${prefix} failed (${rc}):\n${out}\n${err}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${build_dir} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "building ${source_dir} failed (${rc}):\n${out}\n${err}")
  endif()
endfunction()

# expect(DESCRIPTION text EXIT code [CONTAINS strings...] COMMAND program args...)
function(expect)
  cmake_parse_arguments(EXPECT "" "DESCRIPTION;EXIT" "CONTAINS;COMMAND" ${ARGN})
  execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=PLOTS_DATA_DIR --unset=PLOTS_SCRIPTS_DIR ${EXPECT_COMMAND}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(JOIN " " command ${EXPECT_COMMAND})
  if(NOT rc EQUAL EXPECT_EXIT)
    message(FATAL_ERROR "${EXPECT_DESCRIPTION}: exit code ${rc}, expected ${EXPECT_EXIT}\n  ${command}\n${out}\n${err}")
  endif()
  foreach(wanted IN LISTS EXPECT_CONTAINS)
    string(FIND "${out}${err}" "${wanted}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "${EXPECT_DESCRIPTION}: the output lacks '${wanted}'\n  ${command}\n${out}\n${err}")
    endif()
  endforeach()
  message(STATUS "ok: ${EXPECT_DESCRIPTION}")
endfunction()
