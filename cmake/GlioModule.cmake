# The readers scripts/fuzz instruments (tests/fuzz/sources.txt) compile as files of their own in a
# unity build: the fuzz targets link their instrumented objects before the Release archives,
# which must then not hold the same functions inside a unity batch (multiple definitions).
function(glio_skip_unity_for_fuzzed_sources)
  set(list_file ${PROJECT_SOURCE_DIR}/tests/fuzz/sources.txt)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${list_file})
  file(STRINGS ${list_file} lines REGEX "^[a-z]")
  foreach(line ${lines})
    string(REPLACE " " ";" words "${line}")
    list(POP_FRONT words)
    foreach(src ${words})
      if(EXISTS ${PROJECT_SOURCE_DIR}/${src})
        get_filename_component(dir ${PROJECT_SOURCE_DIR}/${src} DIRECTORY)
        if(dir STREQUAL CMAKE_CURRENT_SOURCE_DIR)
          set_source_files_properties(${PROJECT_SOURCE_DIR}/${src}
            PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
        endif()
      endif()
    endforeach()
  endforeach()
endfunction()

# glio_module(name PUBLIC_LIBS ... [PRIVATE_LIBS ...]): a module library from every .cc in the
# calling folder (an INTERFACE library while the folder has headers only).
function(glio_module name)
  cmake_parse_arguments(ARG "" "" "PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
  if(sources)
    glio_add_library(${name} SOURCES ${sources} PUBLIC_LIBS ${ARG_PUBLIC_LIBS}
      PRIVATE_LIBS ${ARG_PRIVATE_LIBS})
    glio_skip_unity_for_fuzzed_sources()
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} INTERFACE ${ARG_PUBLIC_LIBS})
  endif()
endfunction()

# glio_module_tests(module LIBS ...): one GTest executable, <module>_tests, of every
# tests/<module>/*_test.cc (label unit). The headers are parsed, and the executable linked and
# listed for gtest_discover_tests, once per module instead of once per file; ctest still runs
# every TEST as its own process. The files of a module share one program (and, in a unity build,
# one translation unit of up to 8 files): their file-local names must differ.
function(glio_module_tests module)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
  if(tests)
    glio_add_test(${module}_tests SOURCES ${tests} LIBS ${ARG_LIBS} LABELS unit)
  endif()
endfunction()
