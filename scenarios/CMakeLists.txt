# Scenario tests (label scenario): one ctest per scenario file, running it in the loop and
# checking its own expect: thresholds (glio run exits 1 when one is missed).
#   ctest -L scenario -j2 --timeout 120
#
# glio_add_scenario_test(name [TIMEOUT s] [COST s] [LABELS l...] [SETS key=value...]): registers
#   scenario_<name>, which runs glio run scenarios/<name>.yaml [--set key=value...]
#   --out <build>/scenario_runs/<name>. COST: its seconds on the 2-core CI machine, so a fresh
#   ctest -j2 (no timing history yet) starts the longest first and the two cores end together.
#   LABELS: labels besides scenario.
function(glio_add_scenario_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT;COST" "SETS;LABELS" ${ARGN})
  set(set_args)
  foreach(kv ${ARG_SETS})
    list(APPEND set_args --set ${kv})
  endforeach()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.yaml)
    message(FATAL_ERROR "glio_add_scenario_test: scenarios/${name}.yaml does not exist")
  endif()
  add_test(NAME scenario_${name}
    COMMAND $<TARGET_FILE:glio> run ${CMAKE_CURRENT_SOURCE_DIR}/${name}.yaml --threads 1 ${set_args}
            --out ${PROJECT_BINARY_DIR}/scenario_runs/${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set(labels scenario ${ARG_LABELS})
  set_tests_properties(scenario_${name} PROPERTIES LABELS "${labels}" TIMEOUT ${ARG_TIMEOUT})
  if(ARG_COST)
    set_tests_properties(scenario_${name} PROPERTIES COST ${ARG_COST})
  endif()
  if(GLIO_TEST_ENVIRONMENT)
    set_tests_properties(scenario_${name} PROPERTIES ENVIRONMENT "${GLIO_TEST_ENVIRONMENT}")
  endif()
endfunction()

# The scenario suite. Each runs its whole file in the loop and fails when one of its expect:
# thresholds is missed (exit 1) or the input is bad (exit 2). pear, peach and vineyard are
# orchard presets for users' own runs, not part of the suite. COST: seconds measured in CI.
# quick is also the sanitizer build's smoke run (label smoke: scripts/test runs it beside the unit
# label there).
glio_add_scenario_test(quick TIMEOUT 300 COST 7 LABELS smoke)
glio_add_scenario_test(standard TIMEOUT 900 COST 84)
glio_add_scenario_test(outage_60s TIMEOUT 900 COST 105)
glio_add_scenario_test(dense_canopy TIMEOUT 900 COST 61)
glio_add_scenario_test(bumpy TIMEOUT 900 COST 59)
glio_add_scenario_test(vlp16 TIMEOUT 900 COST 27)
glio_add_scenario_test(paper_table2 TIMEOUT 900 COST 125)
glio_add_scenario_test(field TIMEOUT 1200 COST 176)
glio_add_scenario_test(faults TIMEOUT 600 COST 10)
glio_add_scenario_test(false_fix TIMEOUT 600 COST 35)
