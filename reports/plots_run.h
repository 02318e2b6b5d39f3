// More figures of a run folder, in the manner of evo and rpg_trajectory_evaluation:
//   error_map.png   each estimate on the orchard map, coloured by its translation error, with an
//                   inset on its worst stretch;
//   poses.png       x, y, z and roll, pitch, yaw of the truth and every estimate against time;
//   track.png       along-track and lateral error against time, headlands and turns shaded;
//   rpe.png         RPE box plots over 10, 20, 50 and 100 m of path (where the route is long
//                   enough).
// All from the folder's files (gt.tum, est*.tum, errors.csv, report.json): `glio render` and
// `glio score` redraw them.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "reports/csv_io.h"
#include "reports/raster.h"
#include "reports/report_json.h"
#include "reports/tum_io.h"
#include "worlds/world.h"

namespace reports {

struct RunFigures {
  std::string title;                     // scenario and seed
  const worlds::World* world = nullptr;  // orchard underlay; may be null
  Trajectory truth;
  std::vector<std::pair<std::string, Trajectory>> estimates;  // mode, orchard frame
  std::vector<ErrorRow> errors;                               // errors.csv (true_lane: headlands)
  const RunReport* report = nullptr;                          // rpe_segments; may be null
  int width_px = 1600;
};

// Error of each estimate pose against the truth interpolated at its stamp, split along the
// truth's heading (along-track) and across it (lateral, positive to the left), in metres.
struct TrackError {
  std::vector<double> t_s, along_m, lateral_m, norm_m;
};
TrackError ComputeTrackError(const Trajectory& truth, const Trajectory& estimate);
// The largest finite norm_m (0 when there is none: no truth, no estimate).
double LargestError(const TrackError& e);

// Colour of an error value on a blue-green-yellow-red scale (0 = blue, max = red).
Color ErrorColor(double value, double max);

Canvas RenderErrorMap(const RunFigures& figures);
Canvas RenderPoses(const RunFigures& figures);
Canvas RenderTrack(const RunFigures& figures);
// Null canvas size (0 x 0) when no mode has an RPE segment.
Canvas RenderRpeBoxes(const RunFigures& figures);

// Writes error_map.png, poses.png, track.png and (when it has data) rpe.png into `dir`.
void WriteRunFigures(const RunFigures& figures, const std::string& dir);

}  // namespace reports
