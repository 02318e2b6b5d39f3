// Per-point time conventions of LiDAR drivers, detected from a PointCloud2 time field.
//
// Drivers disagree on name, type, unit and reference of the per-point time:
//   Velodyne (velodyne_pointcloud)  "time"       float32  seconds relative to the header stamp
//   RoboSense (rslidar_sdk)         "timestamp"  float64  absolute seconds
//   Ouster (ouster_ros)             "t"          uint32   nanoseconds relative to the stamp
//   Livox / Hesai variants          "timestamp", "time_offset", "offset_time" (float64 / uint32)
// DetectPointTime tries seconds, microseconds and nanoseconds, relative to the stamp or absolute,
// and keeps the reading whose spread within the sweep is closest to the sweep period. A cloud
// without a time field gets times from the azimuth (AzimuthPointTimes): the sensor is assumed to
// turn clockwise seen from above at a constant rate, starting at the first point.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace datasets {

// Field names accepted as per-point time, in order of preference.
inline constexpr const char* kPointTimeFieldNames[] = {"time", "t", "timestamp", "time_offset",
                                                       "offset_time"};

struct PointTimeConvention {
  std::string field;
  std::uint8_t datatype = 0;  // sensor_msgs/PointField datatype
  bool absolute = false;      // true: value is a time since the epoch, else since the stamp
  double scale_s = 1.0;       // seconds per unit of the value (1, 1e-6, 1e-9)
  std::string Describe() const;
};

// Chooses the unit and reference of a time field whose values span [min_value, max_value] in a
// cloud stamped stamp_s; std::nullopt when no reading gives a sweep shorter than 1 s.
std::optional<PointTimeConvention> DetectPointTime(const std::string& field,
                                                   std::uint8_t datatype,
                                                   double min_value,
                                                   double max_value,
                                                   double stamp_s,
                                                   double period_s);

// Time of a raw field value relative to the stamp, in seconds.
inline double PointTimeOffsetS(const PointTimeConvention& c, double value, double stamp_s) {
  return c.absolute ? value * c.scale_s - stamp_s : value * c.scale_s;
}

// Per-point offsets in [0, period_s) from the azimuth swept since the first point (clockwise).
std::vector<float> AzimuthPointTimes(const std::vector<Eigen::Vector3f>& points_lidar,
                                     double period_s);

}  // namespace datasets
