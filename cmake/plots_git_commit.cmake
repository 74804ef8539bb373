# Writes version.cpp with the commit the source tree is at *now*. Run as a
# script at every build (the plots_git_commit target), not once at configure
# time: a build directory lives across commits, and a result that names the
# commit it was configured at, not the one it was built from, misstates its
# provenance. configure_file rewrites OUTPUT only when its text changes, so an
# unchanged commit relinks nothing.
#
# Inputs (-D): SOURCE_DIR, TEMPLATE, OUTPUT, PROJECT_VERSION, GIT_EXECUTABLE
# (empty when git was not found: the commit is then "unknown").
set(PLOTS_GIT_COMMIT "unknown")
if(GIT_EXECUTABLE)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse HEAD WORKING_DIRECTORY ${SOURCE_DIR}
                  OUTPUT_VARIABLE head OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc ERROR_QUIET)
  if(rc EQUAL 0 AND head)
    set(PLOTS_GIT_COMMIT "${head}")
    execute_process(COMMAND ${GIT_EXECUTABLE} status --porcelain --untracked-files=no
                    WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE changes
                    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(changes)
      string(APPEND PLOTS_GIT_COMMIT "-modified")
    endif()
  endif()
endif()
configure_file(${TEMPLATE} ${OUTPUT} @ONLY)
