// Keyframe selection and storage.
// References: Sun et al., Remote Sensing 16:2907 (2024), Algorithm 1; Chen et al., DLIO,
// ICRA 2023 (keyframe thresholds, submap from nearby keyframes).
#include "fusion/keyframes.h"

#include <limits>

namespace fusion {

bool KeyframeMap::IsKeyframe(const Eigen::Isometry3d& T,
                             double distance_m,
                             double rotation_rad) const {
  if (keyframes_.empty()) return true;
  double best = std::numeric_limits<double>::infinity();
  const Keyframe* nearest = nullptr;
  for (const Keyframe& k : keyframes_) {
    const double d = (k.T_world_body.translation() - T.translation()).squaredNorm();
    if (d < best) {
      best = d;
      nearest = &k;
    }
  }
  if (best > distance_m * distance_m) return true;
  const double angle =
      Eigen::AngleAxisd(nearest->T_world_body.linear().transpose() * T.linear()).angle();
  return angle > rotation_rad;
}

std::size_t KeyframeMap::NumPoints() const {
  std::size_t n = 0;
  for (const Keyframe& k : keyframes_) n += k.points_world.size();
  return n;
}

}  // namespace fusion
