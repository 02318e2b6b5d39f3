# CLI tests run the built `glio` binary as a process: build it first.
glio_module_tests(app LIBS glio_harness)
file(GLOB app_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(src ${app_tests})
  get_filename_component(stem ${src} NAME_WE)
  if(TARGET glio AND TARGET app_${stem})
    add_dependencies(app_${stem} glio)
  endif()
endforeach()

# Every tracked C++ file is formatted as .clang-format says (STYLE.md).
add_test(NAME app_clang_format COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-format)
set_tests_properties(app_clang_format PROPERTIES LABELS unit)
