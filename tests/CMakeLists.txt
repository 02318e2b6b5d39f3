# One folder of tests per module (label unit); slurm/ needs a Slurm (label slurm); benchmarks in
# bench/ (glio_bench).
# The sanitizer build (scripts/test) runs the unit label only: it does not compile the slurm tests.
set(test_modules fusion worlds sim reports metrics datasets replay harness app)
if(NOT GLIO_SANITIZE)
  list(APPEND test_modules slurm)
endif()
foreach(module ${test_modules})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
if(BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
