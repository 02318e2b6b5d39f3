// GNSS outage detection and recovery scoring, drift, GNSS counts and timing.
#include "metrics/metrics_outages.h"

#include <algorithm>
#include <cmath>

#include "metrics/metrics_stats.h"

namespace metrics {

namespace {

bool Usable(const GnssEpochRecord& e, const OutageOptions& options) {
  return static_cast<int>(e.status) >= static_cast<int>(options.usable_min_status);
}

// First usable epoch at or after t, or nullptr.
const GnssEpochRecord* NextUsable(const std::vector<GnssEpochRecord>& epochs,
                                  double t,
                                  const OutageOptions& options) {
  for (const GnssEpochRecord& e : epochs) {
    if (e.t_s >= t && Usable(e, options)) return &e;
  }
  return nullptr;
}

}  // namespace

std::vector<OutageInterval> DetectGnssOutages(const std::vector<GnssEpochRecord>& epochs,
                                              const std::vector<OutageInterval>& scheduled,
                                              const OutageOptions& options) {
  std::vector<OutageInterval> out;
  // Scheduled outages end at the GNSS return, which may be later than the scheduled end.
  for (const OutageInterval& s : scheduled) {
    OutageInterval o = s;
    o.cause = s.end_s > s.start_s ? "scheduled" : "none";
    if (!epochs.empty() && s.start_s <= epochs.back().t_s) {
      const GnssEpochRecord* back = NextUsable(epochs, s.end_s, options);
      o.end_s = std::max(s.end_s, back != nullptr ? back->t_s : epochs.back().t_s);
      if (back != nullptr) o.return_status = back->status;
    }
    out.push_back(o);
  }
  const auto overlaps_scheduled = [&](double a, double b) {
    for (std::size_t k = 0; k < scheduled.size(); ++k) {
      if (a <= out[k].end_s && b >= out[k].start_s) return true;
    }
    return false;
  };

  // Runs of unusable epochs: from the first unusable stamp to the next usable one.
  std::size_t i = 0;
  while (i < epochs.size()) {
    if (Usable(epochs[i], options)) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < epochs.size() && !Usable(epochs[j], options)) ++j;
    const double start = epochs[i].t_s;
    const double end = j < epochs.size() ? epochs[j].t_s : epochs.back().t_s;
    if (end - start >= options.min_canopy_outage_s && !overlaps_scheduled(start, end)) {
      const fusion::GnssStatus back =
          j < epochs.size() ? epochs[j].status : fusion::GnssStatus::kNone;
      out.push_back(OutageInterval{start, end, "canopy", back});
    }
    i = j;
  }
  std::sort(out.begin(), out.end(),
            [](const OutageInterval& a, const OutageInterval& b) { return a.start_s < b.start_s; });
  return out;
}

double RecoveryFloor(fusion::GnssStatus returning, const OutageOptions& options) {
  switch (returning) {
    case fusion::GnssStatus::kFloat:
      return options.recovery_floor_float_m;
    case fusion::GnssStatus::kSingle:
      return options.recovery_floor_single_m;
    case fusion::GnssStatus::kFixed:
    case fusion::GnssStatus::kNone:
      break;
  }
  return options.recovery_floor_fixed_m;
}

reports::OutageScore ScoreOutage(const OutageInterval& outage,
                                 const std::vector<double>& t_s,
                                 const std::vector<double>& err_m,
                                 const OutageOptions& options) {
  reports::OutageScore s;
  s.start_s = outage.start_s;
  s.duration_s = outage.end_s - outage.start_s;
  s.cause = outage.cause;
  s.return_status = fusion::ToString(outage.return_status);
  s.recovery_scored = options.score_recovery && outage.cause != "none";
  const std::size_t n = std::min(t_s.size(), err_m.size());

  // Pre-outage RMSE and the recovery threshold.
  double sum_sq = 0.0;
  int count = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (t_s[k] >= outage.start_s - options.pre_window_s && t_s[k] < outage.start_s) {
      sum_sq += err_m[k] * err_m[k];
      ++count;
    }
  }
  s.pre_rmse_m = count > 0 ? std::sqrt(sum_sq / count) : 0.0;
  s.recovery_threshold_m =
      std::max(2.0 * s.pre_rmse_m, RecoveryFloor(outage.return_status, options));

  // Max error during the outage (at the stamp nearest its start when none lies inside) and the
  // error at its end (last stamp <= end, else the first).
  std::size_t at_end = n;
  std::size_t nearest = n;
  bool inside = false;
  for (std::size_t k = 0; k < n; ++k) {
    if (t_s[k] >= outage.start_s && t_s[k] <= outage.end_s) {
      s.max_error_m = inside ? std::max(s.max_error_m, err_m[k]) : err_m[k];
      inside = true;
    }
    if (t_s[k] <= outage.end_s) at_end = k;
    if (nearest == n || std::abs(t_s[k] - outage.start_s) < std::abs(t_s[nearest] - outage.start_s))
      nearest = k;
  }
  if (!inside && nearest < n) s.max_error_m = err_m[nearest];
  if (at_end == n && n > 0) at_end = 0;
  if (at_end < n) s.error_at_end_m = err_m[at_end];
  if (!s.recovery_scored) return s;

  // Recovery: the first stamp >= end from which the error stays below the threshold for the
  // hold time, with data covering the whole hold.
  std::size_t k = 0;
  while (k < n && t_s[k] < outage.end_s) ++k;
  while (k < n) {
    if (!(err_m[k] < s.recovery_threshold_m)) {
      ++k;
      continue;
    }
    std::size_t m = k;
    while (m < n && t_s[m] <= t_s[k] + options.recovery_hold_s &&
           err_m[m] < s.recovery_threshold_m) {
      ++m;
    }
    const bool held = (m == n && t_s[n - 1] >= t_s[k] + options.recovery_hold_s) ||
                      (m < n && t_s[m] > t_s[k] + options.recovery_hold_s);
    if (held) {
      s.recovery_s = t_s[k] - outage.end_s;
      break;
    }
    if (m == n) break;
    k = m + 1;
  }
  return s;
}

double DriftPctPer100m(const Trajectory& gt, const Trajectory& est) {
  constexpr double kStretch_m = 100.0;
  const std::size_t n = std::min(gt.size(), est.size());
  if (n < 2) return 0.0;
  std::vector<double> pct;
  std::size_t start = 0;
  double path_m = 0.0;
  for (std::size_t i = 1; i < n; ++i) {
    path_m += (gt.position_m[i] - gt.position_m[i - 1]).norm();
    const bool last = i + 1 == n;
    if (path_m >= kStretch_m || (last && pct.empty() && path_m >= 1.0)) {
      const Eigen::Vector3d d_est = est.position_m[i] - est.position_m[start];
      const Eigen::Vector3d d_gt = gt.position_m[i] - gt.position_m[start];
      pct.push_back((d_est - d_gt).norm() / path_m * 100.0);
      start = i;
      path_m = 0.0;
    }
  }
  return ComputeStats(pct).mean;
}

reports::GnssCounts CountGnss(const std::vector<GnssEpochRecord>& epochs) {
  reports::GnssCounts c;
  for (const GnssEpochRecord& e : epochs) {
    ++c.epochs;
    switch (e.status) {
      case fusion::GnssStatus::kFixed:
        ++c.fixed;
        break;
      case fusion::GnssStatus::kFloat:
        ++c.float_;
        break;
      case fusion::GnssStatus::kSingle:
        ++c.single;
        break;
      case fusion::GnssStatus::kNone:
        ++c.none;
        break;
    }
    if (e.accepted) ++(*e.accepted ? c.accepted : c.rejected);
  }
  return c;
}

reports::TimingBlock ComputeTiming(const std::vector<double>& scan_ms,
                                   double wall_s,
                                   double sim_s) {
  reports::TimingBlock t;
  if (!scan_ms.empty()) {
    t.scan_ms_median = ComputeStats(scan_ms).median;
    t.scan_ms_p95 = Quantile(scan_ms, 0.95);
    t.scan_ms_max = *std::max_element(scan_ms.begin(), scan_ms.end());
  }
  t.wall_s = wall_s;
  t.sim_s = sim_s;
  t.realtime_factor = wall_s > 0.0 ? sim_s / wall_s : 0.0;
  return t;
}

}  // namespace metrics
