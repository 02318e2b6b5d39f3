# The fusion core: Eigen, GeographicLib and TBB only (dependency rule, DESIGN.md).
glio_module(glio_fusion PUBLIC_LIBS Eigen3::Eigen glio_geographiclib TBB::tbb glio_common
            glio_fusion_types)
# The message types a driver fills (types.h) and the sensor extrinsics (extrinsics.h), header-only,
# so the simulator builds its messages without linking the core.
add_library(glio_fusion_types INTERFACE)
target_include_directories(glio_fusion_types INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(glio_fusion_types INTERFACE Eigen3::Eigen glio_common)
