# Scenarios, the sim -> fusion loop, runs, sweeps and realism checks.
glio_module(glio_harness
  PUBLIC_LIBS glio_sim glio_replay glio_feed glio_fusion glio_metrics glio_datasets glio_reports glio_worlds yaml-cpp nlohmann_json::nlohmann_json
              fmt::fmt TBB::tbb
  PRIVATE_LIBS spdlog::spdlog)
# harness::EmbeddedQuickYaml(): scenarios/quick.yaml compiled in (the default of `glio run`).
include(${PROJECT_SOURCE_DIR}/scenarios/embed_scenario.cmake)
glio_embed_scenario(glio_harness ${PROJECT_SOURCE_DIR}/scenarios/quick.yaml)
