cmake_minimum_required(VERSION 3.22)
project(glio_sim VERSION 0.1.0 LANGUAGES C CXX)

# GLIO-sim: the GLIO fusion core (fusion/) and the orchard simulation-in-the-loop harness.
# Module targets: glio_common (header-only units), glio_fusion_types (header-only messages),
# glio_fusion, glio_feed (the sensor-message stream and its feeder), glio_worlds, glio_sim,
# glio_reports, glio_metrics, glio_datasets, glio_replay (a recording through the core, no
# simulator), glio_harness, and the `glio` CLI. Dependency rule (DESIGN.md): fusion and worlds link nothing of ours.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GLIO_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(GLIO_WERROR "Treat warnings as errors (CI)" OFF)
option(BUILD_BENCHMARKS "Build the glio_bench Google Benchmark executable" ON)
option(BUILD_TESTING "Build the tests" ON)
# OFF: no unit-test executables (label unit); the scenario and slurm tests stay. CI builds its
# Release tree so, because it runs the unit label in the sanitizer build (scripts/test).
option(GLIO_UNIT_TESTS "Build the unit tests (label unit)" ON)
# The Node packages of the MCAP interoperability tests: scripts/setup installs them into build/npm
# of the source tree, which every build folder (build-asan/ too) uses.
set(GLIO_NPM_DIR "${PROJECT_SOURCE_DIR}/build/npm" CACHE PATH "npm prefix with the MCAP test modules")

include(cmake/GlioHelpers.cmake)
include(cmake/GlioModule.cmake)
include(cmake/GlioDependencies.cmake)

if(GLIO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Every test (and the glio processes the CLI and scenario tests start) reads this environment.
  # print_suppressions=0: the suppressed-leak summary would add lines to every child glio's
  # stderr, which the CLI tests read as one-line errors.
  set(GLIO_TEST_ENVIRONMENT
      "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/cmake/lsan.supp:print_suppressions=0")
endif()

# Every module library target; each folder owns its own CMakeLists.txt.
foreach(module common fusion feed worlds sim reports metrics datasets replay harness app)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

# The commit that was built, for report.json ("git" key): regenerated at every build, rewritten
# only when it changes.
set(GLIO_GIT_COMMIT_HEADER ${PROJECT_BINARY_DIR}/generated/glio_git_commit.h)
add_custom_target(glio_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${GLIO_GIT_COMMIT_HEADER}
          -P ${PROJECT_SOURCE_DIR}/cmake/GlioGitCommit.cmake
  BYPRODUCTS ${GLIO_GIT_COMMIT_HEADER}
  COMMENT "Commit of the source tree")
if(TARGET glio_reports)
  add_dependencies(glio_reports glio_git_commit)
  target_include_directories(glio_reports PRIVATE ${PROJECT_BINARY_DIR}/generated)
endif()

if(BUILD_TESTING)
  enable_testing()
  include(GoogleTest)
  add_subdirectory(tests)
  if(EXISTS ${PROJECT_SOURCE_DIR}/scenarios/CMakeLists.txt)
    add_subdirectory(scenarios)
  endif()
endif()
