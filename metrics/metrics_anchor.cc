#include "metrics/metrics_anchor.h"

#include <algorithm>

#include "common/heading.h"
#include "common/pose_interpolation.h"

namespace metrics {

Eigen::Isometry3d InterpolatePose(const reports::Trajectory& trajectory, double t_s) {
  const std::size_t n = trajectory.size();
  if (n == 0) return Eigen::Isometry3d::Identity();
  if (t_s <= trajectory.t_s.front()) return trajectory.Pose(0);
  if (t_s >= trajectory.t_s.back()) return trajectory.Pose(n - 1);
  const auto it = std::upper_bound(trajectory.t_s.begin(), trajectory.t_s.end(), t_s);
  const std::size_t j = static_cast<std::size_t>(it - trajectory.t_s.begin());
  const std::size_t i = j - 1;
  const double span = trajectory.t_s[j] - trajectory.t_s[i];
  const double a = span > 0.0 ? (t_s - trajectory.t_s[i]) / span : 0.0;
  return glio::InterpolatePose(trajectory.position_m[i], trajectory.rotation[i],
                               trajectory.position_m[j], trajectory.rotation[j], a);
}

reports::Trajectory TransformTrajectory(const Eigen::Isometry3d& T_a_b,
                                        const reports::Trajectory& in) {
  reports::Trajectory out;
  out.Reserve(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    const Eigen::Isometry3d T = T_a_b * in.Pose(i);
    out.Push(in.t_s[i], T.translation(), Eigen::Quaterniond(T.linear()));
  }
  return out;
}

Eigen::Isometry3d AnchorToTruth(const reports::Trajectory& truth,
                                const reports::Trajectory& estimate_world,
                                Anchor anchor) {
  if (truth.empty() || estimate_world.empty()) return Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d T_orchard_body = InterpolatePose(truth, estimate_world.t_s.front());
  const Eigen::Isometry3d T_world_body = estimate_world.Pose(0);
  if (anchor == Anchor::kPose) return T_orchard_body * T_world_body.inverse();
  const double yaw =
      glio::HeadingRad(T_orchard_body.linear()) - glio::HeadingRad(T_world_body.linear());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = T_orchard_body.translation() - T.linear() * T_world_body.translation();
  return T;
}

reports::Trajectory AnchorOnTruth(const reports::Trajectory& truth,
                                  const reports::Trajectory& estimate,
                                  Anchor anchor) {
  return TransformTrajectory(AnchorToTruth(truth, estimate, anchor), estimate);
}

}  // namespace metrics
