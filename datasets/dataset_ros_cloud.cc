// PointCloud2 -> the fusion core's PointCloud for the ROS1 bag and ROS 2 MCAP readers: the
// drivers' field layouts and per-point time conventions (datasets/dataset_point_time.h).
#include <fmt/format.h>
#include <sensor_msgs/PointField.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "datasets/dataset_internal.h"
#include "datasets/dataset_point_time.h"
#include "datasets/dataset_ros_decode.h"

namespace datasets::internal {
namespace {

double ReadValue(const std::uint8_t* p, std::uint8_t datatype) {
  using sensor_msgs::PointField;
  switch (datatype) {
    case PointField::INT8: {
      std::int8_t v;
      std::memcpy(&v, p, 1);
      return v;
    }
    case PointField::UINT8: {
      std::uint8_t v;
      std::memcpy(&v, p, 1);
      return v;
    }
    case PointField::INT16: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case PointField::UINT16: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case PointField::INT32: {
      std::int32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case PointField::UINT32: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case PointField::FLOAT32: {
      float v;
      std::memcpy(&v, p, 4);
      return static_cast<double>(v);
    }
    case PointField::FLOAT64: {
      double v;
      std::memcpy(&v, p, 8);
      return v;
    }
    default:
      return std::nan("");
  }
}

std::size_t SizeOf(std::uint8_t datatype) {
  static constexpr std::size_t kSizes[] = {0, 1, 1, 2, 2, 4, 4, 4, 8};
  return datatype <= 8 ? kSizes[datatype] : 0;
}

const sensor_msgs::PointField* FindField(const sensor_msgs::PointCloud2& msg,
                                         std::initializer_list<const char*> names) {
  for (const char* name : names) {
    for (const auto& f : msg.fields) {
      if (f.name == name) return &f;
    }
  }
  return nullptr;
}

// PointCloud2 -> PointCloud (stamped by the caller), before SanitizeCloud. Returns false if the
// sweep has no time field.
bool DecodeCloud(const sensor_msgs::PointCloud2& msg,
                 const std::string& where,
                 double period_s,
                 fusion::PointCloud* cloud,
                 std::string* convention) {
  const auto* fx = FindField(msg, {"x"});
  const auto* fy = FindField(msg, {"y"});
  const auto* fz = FindField(msg, {"z"});
  if (fx == nullptr || fy == nullptr || fz == nullptr) {
    throw glio::InputError(fmt::format("{}: PointCloud2 has no x/y/z fields", where));
  }
  const std::size_t n = static_cast<std::size_t>(msg.width) * msg.height;
  if (msg.is_bigendian || msg.point_step == 0 || msg.data.size() < n * msg.point_step) {
    throw glio::InputError(
        fmt::format("{}: PointCloud2 data is shorter than width*height*point_step "
                    "or big-endian",
                    where));
  }
  for (const auto* f : {fx, fy, fz}) {
    if (SizeOf(f->datatype) == 0 || f->offset + SizeOf(f->datatype) > msg.point_step) {
      throw glio::InputError(
          fmt::format("{}: PointCloud2 field {} has an invalid type or offset", where, f->name));
    }
  }
  const auto* fi = FindField(msg, {"intensity", "reflectivity", "i"});
  const auto* fr = FindField(msg, {"ring", "channel", "line"});
  const sensor_msgs::PointField* ft = nullptr;
  for (const char* name : kPointTimeFieldNames) {
    if ((ft = FindField(msg, {name})) != nullptr) break;
  }
  const auto usable = [&](const sensor_msgs::PointField* f) {
    return f != nullptr && SizeOf(f->datatype) > 0 &&
           f->offset + SizeOf(f->datatype) <= msg.point_step;
  };
  cloud->points_lidar.resize(n);
  cloud->intensity.assign(usable(fi) ? n : 0, 0.0f);
  cloud->ring.assign(usable(fr) ? n : 0, 0);
  std::vector<double> raw_time(usable(ft) ? n : 0);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint8_t* p = msg.data.data() + k * msg.point_step;
    cloud->points_lidar[k] =
        Eigen::Vector3f(static_cast<float>(ReadValue(p + fx->offset, fx->datatype)),
                        static_cast<float>(ReadValue(p + fy->offset, fy->datatype)),
                        static_cast<float>(ReadValue(p + fz->offset, fz->datatype)));
    if (!cloud->intensity.empty()) {
      cloud->intensity[k] = static_cast<float>(ReadValue(p + fi->offset, fi->datatype));
    }
    if (!cloud->ring.empty()) {
      cloud->ring[k] = static_cast<std::uint16_t>(ReadValue(p + fr->offset, fr->datatype));
    }
    if (!raw_time.empty()) raw_time[k] = ReadValue(p + ft->offset, ft->datatype);
  }
  cloud->time_offset_s.clear();
  if (raw_time.empty()) return false;
  // Range of the finite times of finite points.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(raw_time[k]) || !cloud->points_lidar[k].allFinite()) continue;
    lo = std::min(lo, raw_time[k]);
    hi = std::max(hi, raw_time[k]);
  }
  if (!(lo <= hi)) return false;
  const auto detected = DetectPointTime(ft->name, ft->datatype, lo, hi, cloud->t_start_s, period_s);
  if (!detected) {
    throw glio::InputError(
        fmt::format("{}: per-point time field '{}' spans [{}, {}]: not a sweep of "
                    "< 1 s in s, us or ns, relative or absolute",
                    where, ft->name, lo, hi));
  }
  *convention = detected->Describe();
  cloud->time_offset_s.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    cloud->time_offset_s[k] =
        static_cast<float>(PointTimeOffsetS(*detected, raw_time[k], cloud->t_start_s));
  }
  return true;
}

}  // namespace

bool CloudFromRos(const sensor_msgs::PointCloud2& msg,
                  ExactStamps* exact,
                  StreamState* state,
                  const std::string& where,
                  double period_s,
                  const ReadOptions& options,
                  ReadReport* report,
                  fusion::PointCloud* cloud) {
  std::string convention;
  cloud->t_start_s = exact->Take(msg.header.stamp);
  const bool has_time = DecodeCloud(msg, where, period_s, cloud, &convention);
  if (options.on_scan) options.on_scan(exact->next, state->scans_total);
  // The last sweep decides: near t = 0 relative and absolute times look alike.
  if (has_time) report->point_time_convention = convention;
  if (cloud->t_start_s <= state->last_scan) {
    ++report->non_monotonic_dropped;
    return false;
  }
  state->last_scan = cloud->t_start_s;
  if (!SanitizeCloud(cloud, has_time, period_s, report)) return false;
  ++report->num_scans;
  return true;
}

}  // namespace datasets::internal
