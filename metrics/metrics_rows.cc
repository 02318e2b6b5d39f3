// Lane membership, row-switch events and cross-track error.
#include "metrics/metrics_rows.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "metrics/metrics_stats.h"

namespace metrics {

LaneProjection NearestLane(const std::vector<worlds::Lane>& lanes, const Eigen::Vector2d& p_m) {
  LaneProjection best;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (const worlds::Lane& lane : lanes) {
    const std::vector<Eigen::Vector2d>& line = lane.centre_line;
    if (line.empty()) continue;
    if (line.size() == 1) {
      const double d2 = (p_m - line[0]).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        best = LaneProjection{lane.index, std::sqrt(d2), false, Eigen::Vector2d::UnitY()};
      }
      continue;
    }
    const std::size_t last_segment = line.size() - 2;
    for (std::size_t s = 0; s + 1 < line.size(); ++s) {
      const Eigen::Vector2d a = line[s];
      const Eigen::Vector2d ab = line[s + 1] - a;
      const double len2 = ab.squaredNorm();
      const double u = len2 > 0.0 ? (p_m - a).dot(ab) / len2 : 0.0;
      const double uc = std::clamp(u, 0.0, 1.0);
      const double d2 = (p_m - (a + uc * ab)).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        const Eigen::Vector2d dir =
            len2 > 0.0 ? Eigen::Vector2d(ab / std::sqrt(len2)) : Eigen::Vector2d::UnitX();
        // Clamped at the first point of the first segment or the last of the last: beyond the
        // row ends, i.e. in a headland.
        const bool before_start = s == 0 && u < 0.0;
        const bool after_end = s == last_segment && u > 1.0;
        best = LaneProjection{lane.index, std::sqrt(d2), !before_start && !after_end,
                              Eigen::Vector2d(-dir.y(), dir.x())};
      }
    }
  }
  return best;
}

std::vector<RowSample> ClassifyRows(const std::vector<worlds::Lane>& lanes,
                                    const Trajectory& gt,
                                    const Trajectory& est) {
  const std::size_t n = std::min(gt.size(), est.size());
  std::vector<RowSample> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    RowSample& s = out[i];
    s.t_s = gt.t_s[i];
    const Eigen::Vector2d p_gt = gt.position_m[i].head<2>();
    const LaneProjection truth = NearestLane(lanes, p_gt);
    s.in_row = truth.lane >= 0 && truth.inside;
    if (!s.in_row) continue;
    s.true_lane = truth.lane;
    const Eigen::Vector2d p_est = est.position_m[i].head<2>();
    s.est_lane = NearestLane(lanes, p_est).lane;
    s.lateral_err_m = (p_est - p_gt).dot(truth.normal);
  }
  return out;
}

reports::RowSwitchBlock ScoreRowSwitches(const std::vector<RowSample>& samples,
                                         const RowOptions& options) {
  reports::RowSwitchBlock block;
  const std::size_t n = samples.size();

  // Row-correct fraction and |lateral error| over the in-row poses.
  std::vector<double> lateral;
  int in_row = 0;
  int correct = 0;
  for (const RowSample& s : samples) {
    if (!s.in_row) continue;
    ++in_row;
    correct += s.est_lane == s.true_lane ? 1 : 0;
    lateral.push_back(std::abs(s.lateral_err_m));
  }
  block.row_correct_fraction = in_row > 0 ? static_cast<double>(correct) / in_row : 1.0;
  block.lateral_err_m = ComputeStats(lateral);

  // Stamps where the truth enters or leaves the rows (headland transitions).
  std::vector<double> transitions;
  for (std::size_t i = 1; i < n; ++i) {
    if (samples[i].in_row != samples[i - 1].in_row) transitions.push_back(samples[i].t_s);
  }
  const auto near_transition = [&](double t) {
    for (double tt : transitions) {
      if (std::abs(t - tt) <= options.headland_window_s) return true;
    }
    return false;
  };

  // Runs of in-row mismatch with the same truth lane.
  std::size_t i = 0;
  while (i < n) {
    const RowSample& s = samples[i];
    if (!s.in_row || s.est_lane == s.true_lane) {
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    while (j < n && samples[j].in_row && samples[j].true_lane == s.true_lane &&
           samples[j].est_lane != samples[j].true_lane) {
      ++j;
    }
    const double t_end = j < n ? samples[j].t_s : samples[n - 1].t_s;
    if (t_end - s.t_s >= options.min_event_s) {
      reports::RowSwitchEvent e;
      e.t_start_s = s.t_s;
      e.t_end_s = t_end;
      e.true_row = s.true_lane;
      e.est_row = s.est_lane;
      e.at_headland = near_transition(e.t_start_s) || near_transition(e.t_end_s);
      block.headland_count += e.at_headland ? 1 : 0;
      block.events.push_back(e);
    }
    i = j;
  }
  block.count = static_cast<int>(block.events.size());
  return block;
}

}  // namespace metrics
