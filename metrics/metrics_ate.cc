// Absolute trajectory error on associated, aligned pairs.
#include "metrics/metrics_ate.h"

#include <cmath>

#include "common/units.h"

using glio::units::kRadToDeg;

namespace metrics {

namespace {}  // namespace

double RotationAngleRad(const Eigen::Matrix3d& R) {
  // sin(angle) = |vee(R - R^T)| / 2 and cos(angle) = (trace - 1) / 2.
  const Eigen::Vector3d skew(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  return std::atan2(0.5 * skew.norm(), 0.5 * (R.trace() - 1.0));
}

AteErrors ComputeAteErrors(const Trajectory& gt, const Trajectory& est_aligned) {
  AteErrors e;
  const std::size_t n = std::min(gt.size(), est_aligned.size());
  e.trans_m.reserve(n);
  e.rot_deg.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    e.trans_m.push_back((est_aligned.position_m[i] - gt.position_m[i]).norm());
    // Quaternion form of the angle of R_est^T R_gt: 2 atan2(|v|, |w|) is exact near 0 and
    // treats q and -q alike.
    const Eigen::Quaterniond dq = est_aligned.rotation[i].conjugate() * gt.rotation[i];
    e.rot_deg.push_back(2.0 * std::atan2(dq.vec().norm(), std::abs(dq.w())) * kRadToDeg);
  }
  return e;
}

reports::AteBlock ComputeAte(const Trajectory& gt, const Trajectory& est_aligned) {
  const AteErrors e = ComputeAteErrors(gt, est_aligned);
  reports::AteBlock b;
  b.trans_m = ComputeStats(e.trans_m);
  b.rot_deg = ComputeStats(e.rot_deg);
  return b;
}

}  // namespace metrics
