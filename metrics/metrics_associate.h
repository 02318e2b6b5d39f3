// Time association of two trajectories, as evo's sync.associate_trajectories does it.
#pragma once

#include <vector>

#include "reports/tum_io.h"

namespace metrics {

using reports::Trajectory;

inline constexpr double kDefaultMaxTimeDiff_s = 0.01;  // evo's max_diff default

// Matched pairs: truth index gt_index[k] goes with estimate index est_index[k].
struct Association {
  std::vector<int> gt_index;
  std::vector<int> est_index;
  std::size_t size() const { return gt_index.size(); }
};

// Walks the trajectory with fewer poses (the estimate when both have the same count); for each
// of its stamps takes the nearest stamp of the other (the first on a tie) and keeps the pair
// when |dt| <= max_diff_s. Pairs need not be one-to-one; the order is the walked one's.
Association Associate(const Trajectory& gt,
                      const Trajectory& est,
                      double max_diff_s = kDefaultMaxTimeDiff_s);

// For each stamp of `walk`, the index of the nearest stamp in `other` (first on a tie) and
// whether it is within max_diff_s. Exposed for tests.
std::vector<int> NearestStampIndices(const std::vector<double>& walk,
                                     const std::vector<double>& other);

}  // namespace metrics
