// Per-timestamp CSV files of a run folder: errors.csv (one row per mode and associated pose) and
// gnss_fixes.csv (every GNSS fix in the world frame with its receiver state), written by the
// harness and read back by `glio render`.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/input_error.h"

namespace reports {

// errors.csv columns: mode,t,trans_err_m,rot_err_deg,lateral_err_m,gnss_state,clear_sats,
// true_lane,est_lane. Errors are of the unaligned estimate in the orchard frame; lanes are -1
// in headlands; gnss_state is none|single|float|fixed (the latest epoch at t).
struct ErrorRow {
  std::string mode;
  double t_s = 0.0;
  double trans_err_m = 0.0;
  double rot_err_deg = 0.0;
  double lateral_err_m = 0.0;
  std::string gnss_state = "none";
  int clear_sats = 0;
  int true_lane = -1;
  int est_lane = -1;
};

// gnss_fixes.csv columns: t,x,y,z,state,accepted (accepted: 1, 0, or empty when not offered;
// the first mode's health check of sec. 2.1, not the GNSS filter's decision after it).
struct GnssPoint {
  double t_s = 0.0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // antenna fix, orchard frame
  std::string state = "none";
  int accepted = -1;  // 1 accepted, 0 rejected, -1 unknown
};

std::string FormatErrorsCsv(const std::vector<ErrorRow>& rows);
void WriteErrorsCsv(const std::string& path, const std::vector<ErrorRow>& rows);
// Throws glio::InputError (common/input_error.h) naming file:line on a malformed row.
std::vector<ErrorRow> ReadErrorsCsv(const std::string& path);

std::string FormatGnssCsv(const std::vector<GnssPoint>& points);
void WriteGnssCsv(const std::string& path, const std::vector<GnssPoint>& points);
std::vector<GnssPoint> ReadGnssCsv(const std::string& path);

}  // namespace reports
