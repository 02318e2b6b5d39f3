// Row-switch score: in which orchard lane the truth and the estimate are, from the nearest lane
// centre line of worlds::World::lanes, and the periods where they differ (a localization that
// puts the robot in the neighbouring alley is the failure users fear most in orchards).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "reports/report_json.h"
#include "reports/tum_io.h"
#include "worlds/world.h"

namespace metrics {

using reports::Trajectory;

struct RowOptions {
  double min_event_s = 0.5;        // shortest lane mismatch that counts as an event
  double headland_window_s = 3.0;  // events this close to a row entry/exit are "at_headland"
};

// Nearest point of the lane centre lines to a position (orchard frame, xy only).
struct LaneProjection {
  int lane = -1;            // worlds::Lane::index of the nearest lane, -1 without lanes
  double distance_m = 0.0;  // to the centre line
  bool inside = false;      // the nearest point is not a polyline end (i.e. in the row)
  Eigen::Vector2d normal = Eigen::Vector2d::UnitY();  // left unit normal of the line there
};

LaneProjection NearestLane(const std::vector<worlds::Lane>& lanes, const Eigen::Vector2d& p_m);

// Per associated pose: truth lane (-1 in a headland), estimate lane (-1 when truth is in a
// headland), signed cross-track error of the estimate (normal of the true lane; 0 in headlands).
struct RowSample {
  double t_s = 0.0;
  int true_lane = -1;
  int est_lane = -1;
  bool in_row = false;
  double lateral_err_m = 0.0;
};

// gt[i] and est[i] are associated poses in the orchard frame.
std::vector<RowSample> ClassifyRows(const std::vector<worlds::Lane>& lanes,
                                    const Trajectory& gt,
                                    const Trajectory& est);

// Events (>= min_event_s of in-row lane mismatch; t_end is the stamp where the mismatch ended
// or the last stamp), headland events, row-correct fraction and |lateral error| statistics.
reports::RowSwitchBlock ScoreRowSwitches(const std::vector<RowSample>& samples,
                                         const RowOptions& options);

}  // namespace metrics
