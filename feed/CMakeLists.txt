# The sensor-message stream (sensor_message.h, header-only, so the simulator and the dataset
# readers share it without the core) and the feeder that hands it to the estimators: no simulator
# and no dataset format, so a replay of a recording needs neither.
add_library(glio_sensor_message INTERFACE)
target_include_directories(glio_sensor_message INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(glio_sensor_message INTERFACE glio_fusion_types)
glio_module(glio_feed PUBLIC_LIBS glio_sensor_message glio_fusion glio_metrics)
