// A run folder (DESIGN.md): report.json, gt.tum, est.tum (est_<mode>.tum when several modes),
// gnss.tum (healthy fixes), gnss_fixes.csv (every fix with its state), errors.csv, trajectory.png,
// errors.png and index.html (which links scene.png and map.png when they are present).
// All trajectories are in the orchard frame of the world.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "reports/csv_io.h"
#include "reports/report_json.h"
#include "reports/tum_io.h"
#include "worlds/world.h"

namespace reports {

struct RunFolder {
  RunReport report;
  Trajectory truth;
  std::vector<std::pair<std::string, Trajectory>> estimates;  // mode, in report.runs order
  std::vector<GnssPoint> gnss;
  std::vector<ErrorRow> errors;
  std::string scenario_yaml;  // shown in index.html; may be empty
};

// The estimate's file name: est.tum for a single mode, est_<mode>.tum otherwise.
std::string EstimateFileName(const std::string& mode, std::size_t mode_count);

// Writes every file of the folder (creating it), the images last but report.json very last,
// so a complete report.json marks a finished run. `world` may be null (no orchard underlay).
// Throws std::runtime_error naming the path on I/O failure.
void WriteRunFolder(const std::string& dir, const RunFolder& run, const worlds::World* world);

// Reads the data files of a folder back (report.json, gt.tum, est*.tum, gnss_fixes.csv,
// errors.csv; scenario.yaml if present). Throws glio::InputError naming the file.
RunFolder ReadRunFolder(const std::string& dir);

// Redraws trajectory.png, errors.png and index.html from the folder's files (`glio render`).
void RenderRunFolder(const std::string& dir, const worlds::World* world);

}  // namespace reports
