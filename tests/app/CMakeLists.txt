# CLI tests run the built `glio` binary as a process: build it first.
glio_module_tests(app LIBS glio_harness)
if(TARGET glio AND TARGET app_tests)
  add_dependencies(app_tests glio)
endif()

# Every tracked C++ file is formatted as .clang-format says (STYLE.md).
add_test(NAME app_clang_format COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-format)
set_tests_properties(app_clang_format PROPERTIES LABELS unit)
