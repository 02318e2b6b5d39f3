# Sensor simulation: MuJoCo physics, Embree rays, OSMesa rendering.
glio_module(glio_sim
  PUBLIC_LIBS glio_worlds glio_fusion_types glio_sensor_message glio_common mujoco::mujoco embree TBB::tbb
  PRIVATE_LIBS PkgConfig::OSMESA glio_geographiclib)
