# Recorded sensor data: ROS1 bags (librosbag_storage), ROS 2 MCAP (written from its
# specification), KITTI-style folders; read into and written from the fusion core's messages.
# No simulator, so `glio replay` of a real recording links none.
glio_module(glio_datasets
  PUBLIC_LIBS glio_fusion_types glio_sensor_message glio_reports glio_common
  PRIVATE_LIBS glio_rosbag yaml-cpp fmt::fmt PkgConfig::LZ4 PkgConfig::ZSTD BZip2::BZip2)
