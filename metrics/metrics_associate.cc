// Association by nearest time stamp (evo core/sync.py: matching_time_indices with np.argmin).
#include "metrics/metrics_associate.h"

#include <algorithm>
#include <cmath>

namespace metrics {

namespace {

// Brute-force argmin of |other - s| (first minimum), the exact reference for unsorted stamps.
int ArgminBrute(const std::vector<double>& other, double s) {
  int best = 0;
  double best_d = std::abs(other[0] - s);
  for (std::size_t j = 1; j < other.size(); ++j) {
    const double d = std::abs(other[j] - s);
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(j);
    }
  }
  return best;
}

// The same argmin for non-decreasing stamps in O(log n). Rounded |v - s| is non-increasing
// left of s and non-decreasing right of it, so the first minimum is either the first index of
// the left run of equal distances or the first stamp >= s.
int ArgminSorted(const std::vector<double>& other, double s) {
  const auto k =
      static_cast<std::size_t>(std::lower_bound(other.begin(), other.end(), s) - other.begin());
  if (k == 0) return 0;
  const double d_left = std::abs(other[k - 1] - s);
  if (k < other.size() && std::abs(other[k] - s) < d_left) return static_cast<int>(k);
  // First index i < k with |other[i] - s| == d_left.
  const auto first = std::partition_point(other.begin(), other.begin() + static_cast<long>(k),
                                          [&](double v) { return std::abs(v - s) > d_left; });
  return static_cast<int>(first - other.begin());
}

}  // namespace

std::vector<int> NearestStampIndices(const std::vector<double>& walk,
                                     const std::vector<double>& other) {
  std::vector<int> nearest(walk.size(), -1);
  if (other.empty()) return nearest;
  const bool sorted = std::is_sorted(other.begin(), other.end());
  for (std::size_t i = 0; i < walk.size(); ++i) {
    nearest[i] = sorted ? ArgminSorted(other, walk[i]) : ArgminBrute(other, walk[i]);
  }
  return nearest;
}

Association Associate(const Trajectory& gt, const Trajectory& est, double max_diff_s) {
  // evo: the second trajectory (estimate) is "longer" only when it has strictly more poses.
  const bool est_longer = est.size() > gt.size();
  const Trajectory& walk = est_longer ? gt : est;
  const Trajectory& other = est_longer ? est : gt;
  const std::vector<int> nearest = NearestStampIndices(walk.t_s, other.t_s);

  Association a;
  for (std::size_t i = 0; i < walk.size(); ++i) {
    if (nearest[i] < 0) continue;
    const double d = std::abs(other.t_s[static_cast<std::size_t>(nearest[i])] - walk.t_s[i]);
    if (!(d <= max_diff_s)) continue;
    const int walk_index = static_cast<int>(i);
    a.gt_index.push_back(est_longer ? walk_index : nearest[i]);
    a.est_index.push_back(est_longer ? nearest[i] : walk_index);
  }
  return a;
}

}  // namespace metrics
