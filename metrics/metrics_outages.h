// GNSS-dropout recovery: for each outage, how far the estimate drifted and how long it took to
// settle after the fixes came back; and the drift per 100 m of travel.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "fusion/types.h"
#include "reports/report_json.h"
#include "reports/tum_io.h"

namespace metrics {

using reports::Trajectory;

// One GNSS epoch as the run saw it.
struct GnssEpochRecord {
  double t_s = 0.0;
  fusion::GnssStatus status = fusion::GnssStatus::kNone;
  int clear_sats = 0;
  std::optional<bool> accepted;  // the fusion core's health check; unset when not offered
};

// A time interval without usable GNSS, [start_s, end_s]; end_s is the GNSS return.
struct OutageInterval {
  double start_s = 0.0;
  double end_s = 0.0;
  std::string cause = "scheduled";  // "scheduled" | "canopy" | "none" (a scheduled 0 s outage)
  fusion::GnssStatus return_status = fusion::GnssStatus::kNone;  // first usable fix at end_s
};

struct OutageOptions {
  double min_canopy_outage_s = 2.0;  // shortest run of unusable epochs counted as an outage
  fusion::GnssStatus usable_min_status = fusion::GnssStatus::kFloat;  // float or fixed: usable
  double pre_window_s = 10.0;  // window before the outage for the pre-outage RMSE
  // Recovery threshold = max(2 x pre-outage RMSE, the floor of the GNSS state that returns):
  // an estimate that leans on the returning fixes cannot settle closer than they are (RTK fixed
  // cm, float dm, single m; typical horizontal accuracies of an RTK receiver).
  double recovery_floor_fixed_m = 0.10;
  double recovery_floor_float_m = 0.50;
  double recovery_floor_single_m = 2.0;
  double recovery_hold_s = 1.0;  // the error must stay below the threshold this long
  bool score_recovery = true;    // false for modes that use no GNSS: nothing returns to them
};

// The recovery floor of the GNSS state that returns (kNone: the fixed floor).
double RecoveryFloor(fusion::GnssStatus returning, const OutageOptions& options);

// Scheduled outages extended to the first usable fix after them (the receiver re-fixes after
// the sky returns), plus runs of >= min_canopy_outage_s without a usable fix elsewhere
// ("canopy"). A scheduled 0 s outage is kept as cause "none": the same window scored with no
// outage (the error there is what the outage adds to). Each interval gets the state of the
// first usable epoch at its end. Epochs must be in time order; without epochs the scheduled
// intervals are returned.
std::vector<OutageInterval> DetectGnssOutages(const std::vector<GnssEpochRecord>& epochs,
                                              const std::vector<OutageInterval>& scheduled,
                                              const OutageOptions& options);

// Scores one outage on an error time series (t_s ascending, err_m = translation error).
// max_error_m: over [start_s, end_s], or at the stamp nearest start_s when none lies inside.
// recovery_s: from end_s to the first stamp from which the error stays below the threshold for
// recovery_hold_s (the series must extend that far), null if that never happens; not scored
// (recovery_scored false, null) without options.score_recovery or for cause "none".
reports::OutageScore ScoreOutage(const OutageInterval& outage,
                                 const std::vector<double>& t_s,
                                 const std::vector<double>& err_m,
                                 const OutageOptions& options);

// Mean over consecutive non-overlapping 100 m stretches of the truth's path of
// |(p_est_j - p_est_i) - (p_gt_j - p_gt_i)| / length x 100 (percent); a path shorter than
// 100 m is one stretch of its own length; 0 for a path under 1 m. gt[i] and est[i] associated.
double DriftPctPer100m(const Trajectory& gt, const Trajectory& est);

// Counts of the epochs by receiver state and health-check decision.
reports::GnssCounts CountGnss(const std::vector<GnssEpochRecord>& epochs);

// Per-scan time statistics (median, p95, max in ms) and the real-time factor sim_s / wall_s.
reports::TimingBlock ComputeTiming(const std::vector<double>& scan_ms, double wall_s, double sim_s);

}  // namespace metrics
