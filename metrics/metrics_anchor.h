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

// What the anchor corrects of the first pose. kPose: all of it. kPositionYaw: its position and
// heading, not its roll and pitch, for an estimator with an IMU: gravity makes its roll and pitch
// observable, so its world frame's levelling is its own estimate and its error an error of the
// run, as in the 4-DoF alignment of visual-inertial odometry (Zhang & Scaramuzza, "A Tutorial
// on Quantitative Trajectory Evaluation for Visual(-Inertial) Odometry", IROS 2018, sec. III).
// Anchoring its tilt as well would turn the whole run by the static calibration's levelling
// error (the accelerometer's bias over g, a milliradian for an industrial MEMS): free for an
// estimate that stays in that frame (lio), and a tilt of a milliradian, 8 cm over an 80 m row,
// put into one whose GNSS heights have levelled it (glio, gnss).
enum class Anchor { kPose, kPositionYaw };

// kPositionYaw for modes with an IMU, kPose otherwise (ModeTraits).
inline Anchor DefaultAnchor(bool uses_imu) {
  return uses_imu ? Anchor::kPositionYaw : Anchor::kPose;
}

// T_truth_world: maps the first estimated pose onto the truth at the same time (truth
// interpolated), all of it or its position and heading; identity when either is empty.
Eigen::Isometry3d AnchorToTruth(const reports::Trajectory& truth,
                                const reports::Trajectory& estimate_world,
                                Anchor anchor);

// Every pose of `estimate` mapped so that its first pose lies on the truth at that time.
reports::Trajectory AnchorOnTruth(const reports::Trajectory& truth,
                                  const reports::Trajectory& estimate,
                                  Anchor anchor);

}  // namespace metrics
