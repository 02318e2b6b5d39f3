// Anchoring an estimate on the truth by its first pose: the frame a run, a replay and `glio score`
// measure every estimate in. Errors of the anchored estimate are those a robot starting from a
// known pose would see, with no knowledge of the future (unlike a whole-trajectory alignment).
#pragma once

#include <Eigen/Geometry>

#include "reports/tum_io.h"

namespace metrics {

// The pose of `trajectory` at time t_s (linear/slerp interpolation, clamped at the ends).
Eigen::Isometry3d InterpolatePose(const reports::Trajectory& trajectory, double t_s);

// Every pose of `in` (frame b) mapped into frame a: T_a_b * pose.
reports::Trajectory TransformTrajectory(const Eigen::Isometry3d& T_a_b,
                                        const reports::Trajectory& in);

// T_truth_world: maps the first estimated pose onto the truth at the same time (truth
// interpolated); identity when either is empty.
Eigen::Isometry3d AnchorToTruth(const reports::Trajectory& truth,
                                const reports::Trajectory& estimate_world);

// Every pose of `estimate` mapped so that its first pose lies on the truth at that time.
reports::Trajectory AnchorOnTruth(const reports::Trajectory& truth,
                                  const reports::Trajectory& estimate);

}  // namespace metrics
