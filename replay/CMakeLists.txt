# Replay of a recorded dataset through the fusion core, scored and written as a run folder: the
# dataset readers, the feeder, the metrics and the writers only, no simulator (no MuJoCo, Embree or
# OSMesa), so `glio replay` of a real recording needs none.
glio_module(glio_replay
  PUBLIC_LIBS glio_feed glio_datasets glio_metrics glio_reports glio_fusion glio_common
  PRIVATE_LIBS fmt::fmt nlohmann_json::nlohmann_json glio_geographiclib)
