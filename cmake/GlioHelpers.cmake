# Warnings per target (KISS-ICP style, with -Wconversion: every narrowing of a number is spelled
# out where it happens); errors only with GLIO_WERROR (CI).
function(glio_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion)
  if(GLIO_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# glio_add_library(name SOURCES ... [PUBLIC_LIBS ...] [PRIVATE_LIBS ...])
function(glio_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_LIBS} PRIVATE ${ARG_PRIVATE_LIBS})
  glio_set_warnings(${name})
endfunction()

# glio_add_test(name SOURCES ... LIBS ... [LABELS unit|scenario|slurm] [TIMEOUT s]
#               [PROPERTIES prop value ...])
# One GTest executable; every TEST becomes its own ctest entry with the label (and PROPERTIES,
# e.g. FIXTURES_REQUIRED).
function(glio_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS;PROPERTIES" ${ARGN})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  if("unit" IN_LIST ARG_LABELS AND NOT GLIO_UNIT_TESTS)
    return()
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 60)
  endif()
  if(GLIO_SANITIZE)
    # ASan's typical slowdown is 2x (its documentation), UBSan's adds to it; the CLI tests that
    # run a whole sweep took 40 s of their 60 s there.
    math(EXPR ARG_TIMEOUT "${ARG_TIMEOUT} * 3")
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    GLIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GLIO_BINARY_DIR="${PROJECT_BINARY_DIR}"
    GLIO_NPM_MODULES="${GLIO_NPM_DIR}/node_modules")
  glio_set_warnings(${name})
  set(environment "")
  if(GLIO_TEST_ENVIRONMENT)
    set(environment ENVIRONMENT "${GLIO_TEST_ENVIRONMENT}")
  endif()
  gtest_discover_tests(${name}
    PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT} ${environment} ${ARG_PROPERTIES}
    DISCOVERY_TIMEOUT 60)
endfunction()
