#include "feed/core_counts.h"

#include <algorithm>

namespace feed {

std::vector<double> ScanTimesMs(const std::vector<fusion::ScanRecord>& records) {
  std::vector<double> out;
  out.reserve(records.size());
  for (const fusion::ScanRecord& r : records) out.push_back(r.times.total_ms);
  return out;
}

reports::MemoryBlock MemoryFromRecords(const std::vector<fusion::ScanRecord>& records) {
  constexpr double kMb = 1024.0 * 1024.0;
  reports::MemoryBlock m;
  for (const fusion::ScanRecord& r : records) {
    m.local_map_mb_max = std::max(m.local_map_mb_max, static_cast<double>(r.local_map_bytes) / kMb);
  }
  if (!records.empty()) {
    m.local_map_mb_final = static_cast<double>(records.back().local_map_bytes) / kMb;
    m.keyframe_map_mb = static_cast<double>(records.back().keyframe_map_bytes) / kMb;
    m.keyframes = static_cast<int>(records.back().keyframes);
  }
  return m;
}

nlohmann::ordered_json FaultsJson(const fusion::FaultCounters& f,
                                  const std::vector<fusion::ScanRecord>& records) {
  nlohmann::ordered_json j;
  j["empty_scans"] = f.empty_scans;
  j["scans_with_nan"] = f.scans_with_nan;
  j["nan_points"] = f.nan_points;
  j["malformed_scans"] = f.malformed_scans;
  j["imu_gaps"] = f.imu_gaps;
  j["gnss_jumps"] = f.gnss_jumps;
  j["out_of_order_imu"] = f.out_of_order_imu;
  j["out_of_order_scans"] = f.out_of_order_scans;
  j["out_of_order_gnss"] = f.out_of_order_gnss;
  j["registration_failures"] = f.registration_failures;
  j["scans_before_init"] = f.scans_before_init;
  j["imu_inconsistent"] = f.imu_inconsistent;
  j["lidar_gaps"] = f.lidar_gaps;
  int rho = 0;
  for (const fusion::ScanRecord& r : records) rho += r.rho_fallback ? 1 : 0;
  j["rho_fallbacks"] = rho;
  return j;
}

void FillCoreCounts(const fusion::FaultCounters& faults,
                    const fusion::GnssCounters& gnss,
                    const std::vector<fusion::ScanRecord>& records,
                    reports::ModeReport* report) {
  nlohmann::ordered_json& faults_json = report->faults.json();
  faults_json = FaultsJson(faults, records);
  report->memory = MemoryFromRecords(records);
  report->gnss.accepted = gnss.accepted;
  report->gnss.rejected = gnss.received - gnss.accepted;
  // The GNSS filter's own rejections (fusion/gnss_filter.h), of fixes that passed the checks
  // above, and its re-alignments.
  faults_json["gnss_rejected_innovation"] = gnss.rejected_innovation;
  faults_json["gnss_rejected_displacement"] = gnss.rejected_displacement;
  faults_json["gnss_realignments"] = gnss.realignments;
  faults_json["gnss_drift_scale_max"] = gnss.drift_scale_max;
  faults_json["gnss_latency_s"] = gnss.latency_s;
  faults_json["gnss_latency_updates"] = gnss.latency_updates;
  faults_json["gnss_course_updates"] = gnss.course_updates;
  faults_json["gnss_course_rejected"] = gnss.course_rejected;
  faults_json["gnss_track_yaw_deg"] = gnss.track_yaw_deg;
  faults_json["gnss_frame_yaw_sigma_deg"] = gnss.frame_yaw_sigma_deg;
  faults_json["gnss_track_roll_deg"] = gnss.track_roll_deg;
  faults_json["gnss_track_pitch_deg"] = gnss.track_pitch_deg;
  faults_json["gnss_restarts"] = gnss.restarts;
  faults_json["gnss_heading_updates"] = gnss.heading_updates;
  faults_json["gnss_heading_drifts"] = gnss.heading_drifts;
  faults_json["gnss_heading_rejected"] = gnss.heading_rejected;
  faults_json["gnss_gyro_restarts"] = gnss.gyro_restarts;
  faults_json["gnss_gyro_bias_dps"] = gnss.gyro_bias_dps;
  faults_json["gnss_level_updates"] = gnss.level_updates;
  faults_json["gnss_level_drifts"] = gnss.level_drifts;
  faults_json["gnss_level_rejected"] = gnss.level_rejected;
  faults_json["gnss_accel_bias_mg"] = gnss.accel_bias_mg;
  faults_json["gnss_level_scale_max"] = gnss.level_scale_max;
}

}  // namespace feed
