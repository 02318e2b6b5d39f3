// Relative pose error on associated, aligned pairs.
#include "metrics/metrics_rpe.h"

#include <algorithm>
#include <cmath>

#include "common/units.h"
#include "metrics/metrics_ate.h"

using glio::units::kPi;

namespace metrics {

bool ParseRpeUnit(const std::string& text, RpeUnit* unit) {
  if (text == "f") {
    *unit = RpeUnit::kFrames;
  } else if (text == "m") {
    *unit = RpeUnit::kMeters;
  } else {
    return false;
  }
  return true;
}

const char* ToString(RpeUnit unit) { return unit == RpeUnit::kFrames ? "f" : "m"; }

std::vector<std::pair<int, int>> RpePairs(const Trajectory& poses, double delta, RpeUnit unit) {
  std::vector<int> ids;
  const int n = static_cast<int>(poses.size());
  if (unit == RpeUnit::kFrames) {
    const int step = std::max(1, static_cast<int>(std::lround(delta)));
    for (int i = 0; i < n; i += step) ids.push_back(i);
  } else {
    // Path walk on the estimate; the first pose has step length 0 (compared with itself).
    double path_m = 0.0;
    for (int i = 0; i < n; ++i) {
      const std::size_t prev = static_cast<std::size_t>(std::max(0, i - 1));
      path_m += (poses.position_m[static_cast<std::size_t>(i)] - poses.position_m[prev]).norm();
      if (path_m >= delta) {
        ids.push_back(i);
        path_m = 0.0;
      }
    }
  }
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t k = 1; k < ids.size(); ++k) pairs.emplace_back(ids[k - 1], ids[k]);
  return pairs;
}

RpeErrors ComputeRpeErrors(const Trajectory& gt,
                           const Trajectory& est_aligned,
                           double delta,
                           RpeUnit unit) {
  RpeErrors e;
  for (const auto& [i, j] : RpePairs(est_aligned, delta, unit)) {
    const auto a = static_cast<std::size_t>(i);
    const auto b = static_cast<std::size_t>(j);
    const Eigen::Isometry3d gt_rel = gt.Pose(a).inverse() * gt.Pose(b);
    const Eigen::Isometry3d est_rel = est_aligned.Pose(a).inverse() * est_aligned.Pose(b);
    const Eigen::Isometry3d err = gt_rel.inverse() * est_rel;
    e.trans_m.push_back(err.translation().norm());
    e.rot_deg.push_back(RotationAngleRad(err.linear()) * 180.0 / kPi);
  }
  return e;
}

reports::RpeBlock ComputeRpe(const Trajectory& gt,
                             const Trajectory& est_aligned,
                             double delta,
                             RpeUnit unit) {
  const RpeErrors e = ComputeRpeErrors(gt, est_aligned, delta, unit);
  reports::RpeBlock b;
  b.trans_m = ComputeStats(e.trans_m);
  b.rot_deg = ComputeStats(e.rot_deg);
  b.delta = delta;
  b.unit = ToString(unit);
  return b;
}

}  // namespace metrics
