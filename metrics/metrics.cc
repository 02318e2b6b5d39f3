// Run metrics: evo-exact trajectory errors plus the orchard scores of one fusion mode.
#include "metrics/metrics.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace metrics {

TrajectoryMetrics EvaluateTrajectories(const Trajectory& gt,
                                       const Trajectory& est,
                                       const MetricsOptions& options) {
  TrajectoryMetrics m;
  m.association = Associate(gt, est, options.max_time_diff_s);
  if (m.association.size() < 3) {
    throw glio::InputError(fmt::format(
        "only {} pose(s) of the estimate match the ground truth within {} s (need >= 3): "
        "check that both files use the same clock",
        m.association.size(), options.max_time_diff_s));
  }
  m.gt_matched = gt.Select(m.association.gt_index);
  m.est_matched = est.Select(m.association.est_index);
  m.est_aligned = AlignTrajectory(m.gt_matched, m.est_matched, options.align, &m.alignment);
  m.condition =
      AlignmentConditionOf(m.est_matched.position_m, m.gt_matched.position_m, options.align);
  m.ate = ComputeAte(m.gt_matched, m.est_aligned);
  m.ate_anchored = ComputeAte(m.gt_matched, m.est_matched);
  m.rpe = ComputeRpe(m.gt_matched, m.est_aligned, options.rpe_delta, options.rpe_unit);
  m.kitti = ComputeKitti(m.gt_matched, m.est_aligned);
  return m;
}

namespace {

// Index of the latest epoch at or before t (epochs in time order), or -1.
int LatestEpoch(const std::vector<GnssEpochRecord>& epochs, double t) {
  const auto it = std::upper_bound(epochs.begin(), epochs.end(), t,
                                   [](double v, const GnssEpochRecord& e) { return v < e.t_s; });
  return static_cast<int>(it - epochs.begin()) - 1;
}

}  // namespace

std::vector<reports::RpeSegment> ComputeRpeSegments(const Trajectory& gt, const Trajectory& est) {
  std::vector<reports::RpeSegment> out;
  for (const double length_m : {10.0, 20.0, 50.0, 100.0}) {
    const RpeErrors e = ComputeRpeErrors(gt, est, length_m, RpeUnit::kMeters);
    if (e.trans_m.empty()) continue;
    reports::RpeSegment s;
    s.length_m = length_m;
    s.n = static_cast<int>(e.trans_m.size());
    s.min = *std::min_element(e.trans_m.begin(), e.trans_m.end());
    s.q1 = Quantile(e.trans_m, 0.25);
    s.median = Quantile(e.trans_m, 0.5);
    s.q3 = Quantile(e.trans_m, 0.75);
    s.max = *std::max_element(e.trans_m.begin(), e.trans_m.end());
    out.push_back(s);
  }
  return out;
}

reports::AlignmentBlock ToAlignmentBlock(const AlignmentCondition& c) {
  reports::AlignmentBlock b;
  b.singular_values = {c.singular_values[0], c.singular_values[1], c.singular_values[2]};
  b.spread_ratio = c.spread_ratio;
  b.ill_conditioned = c.ill_conditioned;
  b.warning = c.warning;
  return b;
}

RunMetrics ComputeRunMetrics(const RunInputs& inputs, const MetricsOptions& mode_options) {
  RunMetrics out;
  const Trajectory& truth = *inputs.truth;
  const Trajectory& estimate = *inputs.estimate;
  const ModeTraits traits = inputs.traits ? *inputs.traits : TraitsOf(inputs.mode);
  MetricsOptions options = mode_options;
  if (options.align_by_mode) options.align = DefaultAlignment(traits);
  options.outages.score_recovery = traits.uses_gnss;
  out.trajectory = EvaluateTrajectories(truth, estimate, options);
  const TrajectoryMetrics& tm = out.trajectory;
  reports::ModeReport& r = out.report;
  r.headline = traits.uses_gnss ? "anchored" : "aligned";
  r.ate_anchored = tm.ate_anchored;
  r.align = ToString(options.align);
  r.alignment = ToAlignmentBlock(tm.condition);
  r.ate = tm.ate;
  r.rpe = tm.rpe;
  r.rpe_segments = ComputeRpeSegments(tm.gt_matched, tm.est_matched);
  r.kitti = tm.kitti;
  r.matched_poses = static_cast<int>(tm.association.size());

  // Frame-consistent (unaligned) errors: what the robot itself would have believed.
  const AteErrors raw = ComputeAteErrors(tm.gt_matched, tm.est_matched);
  r.drift_pct_per_100m = DriftPctPer100m(tm.gt_matched, tm.est_matched);

  // Rows.
  std::vector<RowSample> rows;
  if (inputs.lanes != nullptr && !inputs.lanes->empty()) {
    rows = ClassifyRows(*inputs.lanes, tm.gt_matched, tm.est_matched);
    r.row_switches = ScoreRowSwitches(rows, options.rows);
  }

  // GNSS outages and counts.
  out.outages = DetectGnssOutages(inputs.gnss, inputs.scheduled_outages, options.outages);
  for (const OutageInterval& o : out.outages) {
    r.gnss_outages.push_back(ScoreOutage(o, tm.gt_matched.t_s, raw.trans_m, options.outages));
  }
  r.gnss = CountGnss(inputs.gnss);
  r.timing = ComputeTiming(inputs.scan_ms, inputs.wall_s, inputs.sim_s);

  // errors.csv rows.
  out.errors.reserve(tm.gt_matched.size());
  for (std::size_t i = 0; i < tm.gt_matched.size(); ++i) {
    reports::ErrorRow e;
    e.mode = inputs.mode;
    e.t_s = tm.gt_matched.t_s[i];
    e.trans_err_m = raw.trans_m[i];
    e.rot_err_deg = raw.rot_deg[i];
    if (!rows.empty()) {
      e.lateral_err_m = rows[i].lateral_err_m;
      e.true_lane = rows[i].true_lane;
      e.est_lane = rows[i].est_lane;
    }
    const int k = LatestEpoch(inputs.gnss, e.t_s);
    if (k >= 0) {
      const GnssEpochRecord& g = inputs.gnss[static_cast<std::size_t>(k)];
      e.gnss_state = fusion::ToString(g.status);
      e.clear_sats = g.clear_sats;
    }
    out.errors.push_back(e);
  }
  return out;
}

}  // namespace metrics
