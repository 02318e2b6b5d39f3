# The glio CLI (the only main()): one file per subcommand, argument parsing only.
file(GLOB GLIO_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(GLIO_APP_SOURCES)
  add_executable(glio ${GLIO_APP_SOURCES})
  target_link_libraries(glio PRIVATE glio_harness glio_replay CLI11::CLI11)
  target_compile_definitions(glio PRIVATE GLIO_VERSION="${PROJECT_VERSION}")
  glio_set_warnings(glio)
  set_target_properties(glio PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()
