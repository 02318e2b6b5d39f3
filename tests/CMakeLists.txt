# One folder of tests per module (label unit); slurm/ needs a Slurm (label slurm); benchmarks in
# bench/ (glio_bench).
foreach(module fusion worlds sim reports metrics datasets replay harness app slurm)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
if(BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
