#include "datasets/dataset_point_time.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace datasets {
namespace {

// sensor_msgs/PointField datatypes.
constexpr std::uint8_t kInt8 = 1, kUint8 = 2, kInt16 = 3, kUint16 = 4, kInt32 = 5, kUint32 = 6,
                       kFloat32 = 7, kFloat64 = 8;

const char* TypeName(std::uint8_t datatype) {
  switch (datatype) {
    case kInt8:
      return "int8";
    case kUint8:
      return "uint8";
    case kInt16:
      return "int16";
    case kUint16:
      return "uint16";
    case kInt32:
      return "int32";
    case kUint32:
      return "uint32";
    case kFloat32:
      return "float32";
    case kFloat64:
      return "float64";
    default:
      return "unknown";
  }
}

const char* UnitName(double scale_s) {
  if (scale_s == 1.0) return "seconds";
  if (scale_s == 1e-6) return "microseconds";
  return "nanoseconds";
}

}  // namespace

std::string PointTimeConvention::Describe() const {
  return fmt::format("field '{}' {}, {}, {}", field, TypeName(datatype),
                     absolute ? "absolute" : "relative to the scan stamp", UnitName(scale_s));
}

std::optional<PointTimeConvention> DetectPointTime(const std::string& field,
                                                   std::uint8_t datatype,
                                                   double min_value,
                                                   double max_value,
                                                   double stamp_s,
                                                   double period_s) {
  // Floats are seconds first (Velodyne, RoboSense), integers nanoseconds first (Ouster).
  const bool is_float = datatype == kFloat32 || datatype == kFloat64;
  const std::vector<double> scales =
      is_float ? std::vector<double>{1.0, 1e-9, 1e-6} : std::vector<double>{1e-9, 1e-6, 1.0};
  constexpr double kMaxSweepS = 1.0;
  std::optional<PointTimeConvention> best;
  double best_score = std::numeric_limits<double>::infinity();
  for (bool absolute : {false, true}) {
    for (double scale : scales) {
      const double lo = min_value * scale - (absolute ? stamp_s : 0.0);
      const double hi = max_value * scale - (absolute ? stamp_s : 0.0);
      if (lo < -kMaxSweepS || hi > kMaxSweepS || hi - lo > kMaxSweepS) continue;
      // Spread closest to the period in log scale, first point closest to the stamp (a sweep
      // starts or ends at its stamp); a zero spread keeps the first candidate.
      const double spread = hi - lo;
      const double score =
          (spread > 0.0 ? std::abs(std::log(spread / period_s)) : 1e3) + std::abs(lo) / period_s;
      if (score < best_score) {
        best_score = score;
        best = PointTimeConvention{field, datatype, absolute, scale};
      }
    }
  }
  return best;
}

std::vector<float> AzimuthPointTimes(const std::vector<Eigen::Vector3f>& points_lidar,
                                     double period_s) {
  constexpr double kTwoPi = 6.283185307179586;
  std::vector<float> offsets(points_lidar.size(), 0.0f);
  if (points_lidar.empty()) return offsets;
  const double yaw0 = std::atan2(points_lidar[0].y(), points_lidar[0].x());
  for (std::size_t i = 0; i < points_lidar.size(); ++i) {
    const double yaw = std::atan2(points_lidar[i].y(), points_lidar[i].x());
    double swept = yaw0 - yaw;  // clockwise: the azimuth decreases
    swept -= kTwoPi * std::floor(swept / kTwoPi);
    offsets[i] = static_cast<float>(swept / kTwoPi * period_s);
  }
  return offsets;
}

}  // namespace datasets
