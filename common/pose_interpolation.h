// The one pose interpolator of every module: the pose a fraction w of the way from pose a to
// pose b, the translation linear and the rotation slerp. Each caller finds its bracketing pair
// and the fraction in its own container: the simulator's physics history
// (sim::InterpolateBodyPose, which renormalises the slerp), the truth of a trajectory
// (metrics::InterpolatePose) and the truth of a KITTI-style folder (its poses.txt).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace glio {

enum class SlerpResult { kAsIs, kNormalized };

inline Eigen::Isometry3d InterpolatePose(const Eigen::Vector3d& p_a,
                                         const Eigen::Quaterniond& q_a,
                                         const Eigen::Vector3d& p_b,
                                         const Eigen::Quaterniond& q_b,
                                         double w,
                                         SlerpResult slerp = SlerpResult::kAsIs) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = (1.0 - w) * p_a + w * p_b;
  const Eigen::Quaterniond q = q_a.slerp(w, q_b);
  T.linear() =
      slerp == SlerpResult::kNormalized ? q.normalized().toRotationMatrix() : q.toRotationMatrix();
  return T;
}

}  // namespace glio
