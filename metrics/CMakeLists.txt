# Trajectory metrics (evo's ATE / RPE, KITTI segments, row switches, GNSS-outage recovery) and
# what each mode is scored by: no simulator, so `glio eval` and a user's scoring link none.
glio_module(glio_metrics
  PUBLIC_LIBS glio_reports glio_worlds glio_fusion_types glio_common Eigen3::Eigen
  PRIVATE_LIBS fmt::fmt)
