// KITTI odometry figures (devkit evaluate_odometry.cpp: calcSequenceErrors + saveStats), in
// double. Reference: A. Geiger et al., "Are we ready for autonomous driving? The KITTI vision
// benchmark suite", CVPR 2012.
#pragma once

#include <vector>

#include "reports/report_json.h"
#include "reports/tum_io.h"

namespace metrics {

using reports::Trajectory;

// One evaluated segment: errors per metre of segment length.
struct KittiSegment {
  int first_frame = 0;
  int last_frame = 0;
  double length_m = 0.0;
  double t_err_per_m = 0.0;      // |translation error| / length
  double r_err_rad_per_m = 0.0;  // rotation error / length
};

// Segments from frames 0, 10, 20, ... of lengths 100, 200, ..., 800 m along the ground truth;
// the end frame is the first whose path distance exceeds start + length strictly.
std::vector<KittiSegment> KittiSegments(const Trajectory& gt, const Trajectory& est_aligned);

// t_err_pct = 100 x mean t_err, r_err_deg_per_100m = mean r_err x 180/pi x 100 over all
// segments pooled; null figures when no segment fits.
reports::KittiBlock ComputeKitti(const Trajectory& gt, const Trajectory& est_aligned);

}  // namespace metrics
