# plots_require(PACKAGE DEBIAN_PACKAGE [find_package arguments...]): finds a
# library plots builds against, and when it is missing (or too old) stops
# with a message that says how to install it, instead of CMake's own about
# configuration files, which does not name the distribution's package.
macro(plots_require package debian_package)
  find_package(${package} ${ARGN} QUIET)
  if(NOT ${package}_FOUND)
    string(REPLACE ";" " " plots_require_arguments "${ARGN}")
    message(FATAL_ERROR
      "plots needs ${package} (find_package(${package} ${plots_require_arguments})), which CMake did not find.\n"
      "Install the Debian package ${debian_package}:\n"
      "  sudo apt-get install ${debian_package}\n"
      "or run scripts/setup.sh, which installs every package plots builds against. If it is installed in "
      "another prefix, add that prefix to CMAKE_PREFIX_PATH.")
  endif()
endmacro()
