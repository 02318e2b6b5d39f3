# All third-party packages, found once, as Debian 12 ships them (see scripts/setup).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(TBB REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
add_library(glio_geographiclib INTERFACE)
target_include_directories(glio_geographiclib SYSTEM INTERFACE ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(glio_geographiclib INTERFACE ${GeographicLib_LIBRARIES})

find_package(mujoco REQUIRED)
find_package(embree 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(PNG REQUIRED)
# MCAP chunk compression (LZ4 frames, Zstandard): liblz4-dev, libzstd-dev.
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
# A ROS1 bag's bz2 chunks, decompressed to check them before rosbag reads them: libbz2-dev.
find_package(BZip2 REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_path(STB_INCLUDE_DIR stb/stb_easy_font.h REQUIRED)
add_library(glio_stb INTERFACE)
target_include_directories(glio_stb SYSTEM INTERFACE ${STB_INCLUDE_DIR})

find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)

# ROS1 bags without ROS (librosbag-dev). ament_cmake needs Debian's python3. The message
# packages nav_msgs, geometry_msgs, tf2_msgs are header-only in /usr/include; their CMake
# configs want catkin, so only sensor_msgs is found through CMake.
find_package(rosbag_storage REQUIRED)
find_package(roscpp_serialization REQUIRED)
find_package(rostime REQUIRED)
find_package(cpp_common REQUIRED)
find_package(sensor_msgs REQUIRED)
add_library(glio_rosbag INTERFACE)
target_include_directories(glio_rosbag SYSTEM INTERFACE
  ${rosbag_storage_INCLUDE_DIRS} ${sensor_msgs_INCLUDE_DIRS}
)
target_link_libraries(glio_rosbag INTERFACE
  ${rosbag_storage_LIBRARIES} ${roscpp_serialization_LIBRARIES} ${rostime_LIBRARIES}
  ${cpp_common_LIBRARIES})

if(BUILD_TESTING)
  find_package(GTest REQUIRED)
endif()
if(BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
