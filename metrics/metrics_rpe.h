// Relative pose error (evo's RPE with filters.filter_pairs_by_index / filter_pairs_by_path).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "metrics/metrics_stats.h"
#include "reports/report_json.h"
#include "reports/tum_io.h"

namespace metrics {

using reports::Trajectory;

enum class RpeUnit { kFrames, kMeters };

// Parses "f" | "m"; false for anything else.
bool ParseRpeUnit(const std::string& text, RpeUnit* unit);
const char* ToString(RpeUnit unit);

// Index pairs (i, j), never overlapping. kFrames: 0, d, 2d, ... and consecutive ones of those
// (delta is rounded to an integer >= 1). kMeters: walking from index 0, the step lengths of
// `poses` are summed; when the sum reaches >= delta the index is recorded and the sum reset
// (the remainder is dropped); pairs are consecutive recorded indices (index 0 is not recorded).
std::vector<std::pair<int, int>> RpePairs(const Trajectory& poses, double delta, RpeUnit unit);

struct RpeErrors {
  std::vector<double> trans_m;
  std::vector<double> rot_deg;
};

// Error of pair (i, j): inv(inv(G_i) G_j) * (inv(E_i) E_j); pairs chosen on est_aligned.
RpeErrors ComputeRpeErrors(const Trajectory& gt,
                           const Trajectory& est_aligned,
                           double delta,
                           RpeUnit unit);
reports::RpeBlock ComputeRpe(const Trajectory& gt,
                             const Trajectory& est_aligned,
                             double delta,
                             RpeUnit unit);

}  // namespace metrics
