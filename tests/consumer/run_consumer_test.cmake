# The package as users get it: installs the built plots into a scratch
# prefix, then
#  - builds a discrete-only project where Box2D and NLopt cannot be found,
#  - builds a project that asks for the continuous component,
#  - builds the tea example plugin (examples/tea), holds it to plots::testing's
#    checks, and runs it through the installed plots-run, plots-bench and
#    plots-demos with --plugin.
include(${CMAKE_CURRENT_LIST_DIR}/consumer_helpers.cmake)

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
install_plots(${PLOTS_BUILD_DIR} ${prefix})
set(bin ${prefix}/bin)

# The core library does not depend on the continuous module's libraries.
find_program(readelf readelf)
if(readelf)
  file(GLOB core_library ${prefix}/lib*/libplots.so)
  execute_process(COMMAND ${readelf} -d ${core_library} OUTPUT_VARIABLE dynamic)
  if(dynamic MATCHES "box2d|nlopt|plots_continuous")
    message(FATAL_ERROR "libplots.so needs a continuous library:\n${dynamic}")
  endif()
endif()

build_against(${CONSUMER_SOURCE_DIR}/discrete ${WORK_DIR}/discrete ${prefix}
              -DCMAKE_DISABLE_FIND_PACKAGE_box2d=ON -DCMAKE_DISABLE_FIND_PACKAGE_NLopt=ON)
expect(DESCRIPTION "a discrete-only consumer learns its demo" EXIT 0 CONTAINS "learned the counter pattern"
       COMMAND ${WORK_DIR}/discrete/consumer)

build_against(${CONSUMER_SOURCE_DIR}/continuous ${WORK_DIR}/continuous ${prefix})
expect(DESCRIPTION "a continuous consumer learns its demo" EXIT 0 CONTAINS "learned the slider"
       COMMAND ${WORK_DIR}/continuous/continuous_consumer)

# The tea plugin, written outside the tree against the installed package.
build_against(${TEA_SOURCE_DIR} ${WORK_DIR}/tea ${prefix})
set(tea ${WORK_DIR}/tea/libtea.so)
expect(DESCRIPTION "plots::testing's checks pass tea" EXIT 0
       CONTAINS "ok    same seed, same run" "tea x sketch, seed 3: learned" "tea passes every check"
       COMMAND ${WORK_DIR}/tea/tea_check ${tea})
expect(DESCRIPTION "plots-run learns tea through --plugin" EXIT 0
       CONTAINS "environment  tea (H = 83" "result       learned"
       COMMAND ${bin}/plots-run --plugin ${tea} --env tea --agent sketch)
expect(DESCRIPTION "plots-run --check passes tea" EXIT 0 CONTAINS "ok    reset restores the initial state" "conforms"
       COMMAND ${bin}/plots-run --plugin ${tea} --check --env tea)
expect(DESCRIPTION "plots-bench runs tea" EXIT 0 CONTAINS "1 environments (tea) x 2 agents" "tea          bps"
       "3/3"
       COMMAND ${bin}/plots-bench --plugin ${tea} --envs tea --agents bps,oracle --seeds 3 --jobs 2
               --csv ${WORK_DIR}/tea.csv)
expect(DESCRIPTION "plots-demos finds the tea demo up to date" EXIT 0 CONTAINS "ok     ${WORK_DIR}/tea/tea.json"
       COMMAND ${bin}/plots-demos --plugin ${tea} --env tea)
expect(DESCRIPTION "a bare plugin name is found in PLOTS_PLUGIN_PATH" EXIT 0 CONTAINS "tea for three"
       COMMAND ${CMAKE_COMMAND} -E env PLOTS_PLUGIN_PATH=/nonexistent:${WORK_DIR}/tea ${bin}/plots-run --plugin tea --list)
expect(DESCRIPTION "plots-run saves tea's learned plan" EXIT 0 CONTAINS "plan file"
       COMMAND ${bin}/plots-run --plugin ${tea} --env tea --agent oracle --save-plan ${WORK_DIR}/tea.plan.json)
expect(DESCRIPTION "plots-run replays tea's plan" EXIT 0 CONTAINS "reproduces the demonstration: 83 of 83 steps"
       COMMAND ${bin}/plots-run --plugin ${tea} --replay ${WORK_DIR}/tea.plan.json)
expect(DESCRIPTION "without the plugin, tea is unknown" EXIT 2 CONTAINS "unknown environment 'tea'"
       COMMAND ${bin}/plots-run --env tea)
