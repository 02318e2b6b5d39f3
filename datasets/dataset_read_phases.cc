// The shared steps of the readers' phases (dataset_internal.h, ReadInPhases): the fallback
// extrinsics, the repairs of one sweep, the report's closing fields and warnings.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/input_error.h"
#include "datasets/dataset_checks.h"
#include "datasets/dataset_internal.h"
#include "datasets/dataset_point_time.h"

namespace datasets::internal {

bool SanitizeCloud(fusion::PointCloud* cloud, bool has_time, double period_s, ReadReport* report) {
  // Drop non-finite points, keeping the arrays in step.
  const std::size_t n = cloud->points_lidar.size();
  const bool has_intensity = cloud->intensity.size() == n;
  const bool has_ring = cloud->ring.size() == n;
  const bool time_ok = has_time && cloud->time_offset_s.size() == n;
  // A point time far outside the sweep (e.g. 1e30 s) is impossible: the point is dropped.
  const double max_offset_s = kMaxPointTimePeriods * period_s;
  std::size_t kept = 0;
  std::size_t bad_times = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const bool finite =
        cloud->points_lidar[i].allFinite() && (!time_ok || std::isfinite(cloud->time_offset_s[i]));
    if (!finite) continue;
    if (time_ok && !(std::abs(static_cast<double>(cloud->time_offset_s[i])) <= max_offset_s)) {
      ++bad_times;
      continue;
    }
    cloud->points_lidar[kept] = cloud->points_lidar[i];
    if (has_intensity) cloud->intensity[kept] = cloud->intensity[i];
    if (has_ring) cloud->ring[kept] = cloud->ring[i];
    if (time_ok) cloud->time_offset_s[kept] = cloud->time_offset_s[i];
    ++kept;
  }
  report->nan_points_dropped += n - kept - bad_times;
  report->impossible_point_times_dropped += bad_times;
  cloud->points_lidar.resize(kept);
  if (has_intensity) cloud->intensity.resize(kept);
  if (has_ring) cloud->ring.resize(kept);
  if (time_ok) cloud->time_offset_s.resize(kept);
  if (kept == 0) {
    ++report->empty_scans_dropped;
    return false;
  }
  if (!has_ring) {
    cloud->ring.assign(kept, 0);
    ++report->scans_without_ring;
  }
  if (!time_ok) {
    cloud->time_offset_s = AzimuthPointTimes(cloud->points_lidar, period_s);
    ++report->scans_without_point_time;
  }
  // Offsets must be >= 0: a stamp at the end of the sweep (negative offsets) moves to its start.
  float min_offset = std::numeric_limits<float>::infinity();
  for (float t : cloud->time_offset_s) min_offset = std::min(min_offset, t);
  if (min_offset < 0.0f) {
    cloud->t_start_s += static_cast<double>(min_offset);
    for (float& t : cloud->time_offset_s) t -= min_offset;
  }
  return true;
}

void SummarizeWarnings(ReadReport* r) {
  if (r->nan_points_dropped > 0) {
    r->warnings.push_back(fmt::format("dropped {} NaN/inf points", r->nan_points_dropped));
  }
  if (r->scans_without_point_time > 0) {
    r->warnings.push_back(fmt::format(
        "{} scans had no per-point time: times set from azimuth (constant-velocity deskew)",
        r->scans_without_point_time));
  }
  if (r->scans_without_ring > 0) {
    r->warnings.push_back(
        fmt::format("{} scans had no ring field: ring set to 0", r->scans_without_ring));
  }
  if (r->non_monotonic_dropped > 0) {
    r->warnings.push_back(
        fmt::format("dropped {} messages whose stamp did not increase on their topic",
                    r->non_monotonic_dropped));
  }
  if (r->impossible_imu_dropped > 0) {
    r->warnings.push_back(
        fmt::format("dropped {} IMU samples that are non-finite or far beyond any IMU's range",
                    r->impossible_imu_dropped));
  }
  if (r->impossible_point_times_dropped > 0) {
    r->warnings.push_back(fmt::format(
        "dropped {} points whose time is more than {} sweep periods from the scan stamp",
        r->impossible_point_times_dropped, kMaxPointTimePeriods));
  }
  if (r->empty_scans_dropped > 0) {
    r->warnings.push_back(
        fmt::format("dropped {} scans without valid points", r->empty_scans_dropped));
  }
}

void FinishReport(const std::string& no_scans_error, ReadReport* report) {
  if (report->point_time_convention.empty()) {
    report->point_time_convention = "none (per-point time from azimuth)";
  }
  if (report->num_scans == 0) throw glio::InputError(no_scans_error);
  SummarizeWarnings(report);
}

void UseFallbackExtrinsics(const ReadOptions& options,
                           const std::string& missing,
                           DatasetMetadata* metadata,
                           ReadReport* report) {
  if (options.has_default_extrinsics) metadata->extrinsics = options.default_extrinsics;
  report->extrinsics_source = options.has_default_extrinsics ? "preset" : "default (Table 1)";
  report->warnings.push_back(missing + ": using " + report->extrinsics_source);
}

}  // namespace datasets::internal
