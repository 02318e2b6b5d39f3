// KITTI devkit segment errors.
#include "metrics/metrics_kitti.h"

#include <algorithm>
#include <cmath>

#include "common/units.h"

using glio::units::kPi;

namespace metrics {

namespace {
constexpr int kStepFrames = 10;
constexpr double kLengths_m[] = {100, 200, 300, 400, 500, 600, 700, 800};
}  // namespace

std::vector<KittiSegment> KittiSegments(const Trajectory& gt, const Trajectory& est_aligned) {
  const std::size_t n = std::min(gt.size(), est_aligned.size());
  // Path distance accumulated along the ground truth.
  std::vector<double> dist(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) {
    dist[i] = dist[i - 1] + (gt.position_m[i] - gt.position_m[i - 1]).norm();
  }

  std::vector<KittiSegment> out;
  for (std::size_t first = 0; first < n; first += kStepFrames) {
    // lastFrameFromSegmentLength: first frame strictly beyond start + length (monotone in the
    // length, so each search continues where the shorter one stopped).
    std::size_t last = first;
    for (double len : kLengths_m) {
      while (last < n && !(dist[last] > dist[first] + len)) ++last;
      if (last == n) continue;
      const Eigen::Isometry3d gt_delta = gt.Pose(first).inverse() * gt.Pose(last);
      const Eigen::Isometry3d est_delta =
          est_aligned.Pose(first).inverse() * est_aligned.Pose(last);
      const Eigen::Isometry3d err = est_delta.inverse() * gt_delta;
      const double c = std::clamp(0.5 * (err.linear().trace() - 1.0), -1.0, 1.0);
      KittiSegment s;
      s.first_frame = static_cast<int>(first);
      s.last_frame = static_cast<int>(last);
      s.length_m = len;
      s.t_err_per_m = err.translation().norm() / len;
      s.r_err_rad_per_m = std::acos(c) / len;
      out.push_back(s);
    }
  }
  return out;
}

reports::KittiBlock ComputeKitti(const Trajectory& gt, const Trajectory& est_aligned) {
  const std::vector<KittiSegment> segments = KittiSegments(gt, est_aligned);
  reports::KittiBlock b;
  b.segments = static_cast<int>(segments.size());
  if (segments.empty()) return b;
  double t_sum = 0.0;
  double r_sum = 0.0;
  for (const KittiSegment& s : segments) {
    t_sum += s.t_err_per_m;
    r_sum += s.r_err_rad_per_m;
  }
  const double count = static_cast<double>(segments.size());
  b.t_err_pct = 100.0 * t_sum / count;
  b.r_err_deg_per_100m = r_sum / count * 180.0 / kPi * 100.0;
  return b;
}

}  // namespace metrics
