# A relocatable install: installs plots into a scratch prefix, moves the
# whole tree elsewhere, and runs the installed tools from there with no
# PLOTS_DATA_DIR. They must find their data (demos, craft tasks, scripts)
# beside themselves, never in the build's source tree: the demo a result
# names lies under the moved prefix.
include(${CMAKE_CURRENT_LIST_DIR}/consumer_helpers.cmake)

file(REMOVE_RECURSE ${WORK_DIR})
install_plots(${PLOTS_BUILD_DIR} ${WORK_DIR}/installed)
file(RENAME ${WORK_DIR}/installed ${WORK_DIR}/moved)
set(bin ${WORK_DIR}/moved/bin)
set(data ${WORK_DIR}/moved/share/plots/data)

expect(DESCRIPTION "the moved plots-run learns island from the moved data" EXIT 0
       CONTAINS "result       learned" "demo ${data}/demos/island.json"
       COMMAND ${bin}/plots-run --env island --agent sketch)
expect(DESCRIPTION "the moved plots-run lists the craft tasks of the moved data" EXIT 0 CONTAINS "island" "gem"
       COMMAND ${bin}/plots-run --list)
expect(DESCRIPTION "the moved plots-run learns the arm with the moved continuous library" EXIT 0
       CONTAINS "\"source\": \"${data}/demos/arm.json\""
       COMMAND ${bin}/plots-run --env arm --agent cobyla-sketch --json)
expect(DESCRIPTION "the moved plots-bench runs the paper's environments" EXIT 0
       CONTAINS "island       bps" "gem          bps" "2/2"
       COMMAND ${bin}/plots-bench --agents bps --seeds 2 --jobs 2 --json ${WORK_DIR}/bench.json)
file(READ ${WORK_DIR}/bench.json bench)
string(FIND "${bench}" "${data}/demos/island.json" at)
if(at EQUAL -1)
  message(FATAL_ERROR "plots-bench --json does not name the moved island demo:\n${bench}")
endif()
expect(DESCRIPTION "the moved plots-demos checks the moved demos" EXIT 0 CONTAINS "ok     ${data}/demos/cpr.json"
       COMMAND ${bin}/plots-demos)
