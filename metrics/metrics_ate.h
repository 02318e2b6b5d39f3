// Absolute trajectory error (evo's APE, translation_part and rotation_angle_deg).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "metrics/metrics_stats.h"
#include "reports/report_json.h"
#include "reports/tum_io.h"

namespace metrics {

using reports::Trajectory;

// Rotation angle of R in radians, in [0, pi], accurate for small angles (atan2 of the skew part).
double RotationAngleRad(const Eigen::Matrix3d& R);

// Per-pair errors of an aligned, associated estimate (gt[i] goes with est[i]).
struct AteErrors {
  std::vector<double> trans_m;  // |p_est - p_gt|
  std::vector<double> rot_deg;  // angle of R_est^T R_gt, degrees in [0, 180]
};

AteErrors ComputeAteErrors(const Trajectory& gt, const Trajectory& est_aligned);
reports::AteBlock ComputeAte(const Trajectory& gt, const Trajectory& est_aligned);

}  // namespace metrics
