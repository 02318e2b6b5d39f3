// The run and sweep figures: trajectory.png (top view of the orchard with truth, estimates, GNSS
// fixes, outages and row-switch events), errors.png (error vs time per mode with outages and
// GNSS state) and sweep.png (outage scores vs a swept value, median and percentile bands).
// Every input can be reloaded from a run folder (gt.tum, est_<mode>.tum, gnss_fixes.csv,
// errors.csv, report.json, world.json), so `glio render` redraws the same pictures.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "reports/csv_io.h"
#include "reports/raster.h"
#include "reports/report_json.h"
#include "reports/tum_io.h"
#include "worlds/world.h"

namespace reports {

// A fixed colour per fusion mode (glio, lio, lo, then others by order).
Color ModeColor(const std::string& mode, int order = 0);
// Colour of a GNSS receiver state (fixed, float, single, none).
Color GnssStateColor(const std::string& state);
// Colour of GNSS outages (bands, shading) in every figure.
inline constexpr Color kOutageColor{240, 210, 40, 255};

struct TimeInterval {
  double start_s = 0.0;
  double end_s = 0.0;
};

// The outages of a report (the first mode's list: they are the same for every mode).
std::vector<TimeInterval> OutageIntervals(const RunReport& report);

// The ground area a map figure shows (trajectory.png, error_map.png): the orchard's trees and the
// truth, and every estimate that is not far off the map. An estimate is far off the map when its
// largest error `peak_m` (LargestError of its ComputeTrackError, plots_run.h) is far off the
// other estimates' (see kOffScaleRatio) and holding it would more than double the map's area:
// mode gnss dead-reckoning a 60 s outage left the orchard as a strip across a 120 m square. Those
// are clipped to the map and named with their largest error.
struct MapExtent {
  Eigen::AlignedBox2d bounds_m;  // padded by pad_m
  std::vector<bool> off_map;     // per estimate: left out of bounds_m
};
MapExtent MapExtentOf(const worlds::World* world,
                      const Trajectory& truth,
                      const std::vector<std::pair<std::string, Trajectory>>& estimates,
                      const std::vector<double>& peak_m,
                      double pad_m);

struct TrajectoryPlot {
  std::string title;
  const worlds::World* world = nullptr;  // orchard underlay; null draws trajectories only
  Trajectory truth;                      // orchard frame
  std::vector<std::pair<std::string, Trajectory>> estimates;  // mode, orchard frame
  std::vector<GnssPoint> gnss;
  std::vector<TimeInterval> outages;
  std::vector<std::pair<std::string, std::vector<RowSwitchEvent>>> row_switches;  // per mode
  int width_px = 1600;
};

struct ErrorsPlot {
  std::string title;
  std::vector<ErrorRow> rows;  // all modes, as in errors.csv
  std::vector<TimeInterval> outages;
  int width_px = 1600;
  int height_px = 900;
};

// One run of a sweep, one mode: the swept value and the scores of its first outage.
struct SweepPoint {
  std::string mode;
  double x = 0.0;
  double max_error_m = 0.0;
  std::optional<double> recovery_s;  // null: never recovered (when scored)
  double ate_rmse_m = 0.0;           // the mode's headline ATE
  bool recovery_scored = true;       // false: not drawn in the recovery panel (no GNSS)
};

struct SweepPlot {
  std::string title;
  std::string x_label = "outage duration [s]";
  std::vector<SweepPoint> points;
  int width_px = 1600;
  int height_px = 800;
};

Canvas RenderTrajectory(const TrajectoryPlot& plot);
Canvas RenderErrors(const ErrorsPlot& plot);
Canvas RenderSweep(const SweepPlot& plot);

// Render and write the PNG; throw std::runtime_error naming the path on I/O failure.
void WriteTrajectoryPng(const TrajectoryPlot& plot, const std::string& path);
void WriteErrorsPng(const ErrorsPlot& plot, const std::string& path);
void WriteSweepPng(const SweepPlot& plot, const std::string& path);

}  // namespace reports
