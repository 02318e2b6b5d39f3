// Run metrics: the entry points the loop, replay and `glio eval` call. Everything else of the
// metrics_* files is reachable from here.
//   EvaluateTrajectories: evo-exact ATE/RPE and KITTI of two trajectory files.
//   ComputeRunMetrics:    those plus row switches, GNSS-dropout recovery, drift, GNSS counts,
//                         and the per-timestamp error rows of errors.csv, for one fusion mode.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "metrics/metrics_align.h"
#include "metrics/metrics_anchor.h"
#include "metrics/metrics_associate.h"
#include "metrics/metrics_ate.h"
#include "metrics/metrics_kitti.h"
#include "metrics/metrics_outages.h"
#include "metrics/metrics_rows.h"
#include "metrics/metrics_rpe.h"
#include "metrics/metrics_stats.h"
#include "metrics/mode_traits.h"
#include "reports/csv_io.h"
#include "reports/report_json.h"
#include "worlds/world.h"

namespace metrics {

struct MetricsOptions {
  AlignMode align = AlignMode::kSe3;  // evo_ape/evo_rpe -a (se3), -as (sim3), posyaw, none
  bool align_by_mode = true;          // ComputeRunMetrics: DefaultAlignment of the mode instead
  double max_time_diff_s = kDefaultMaxTimeDiff_s;
  double rpe_delta = 1.0;
  RpeUnit rpe_unit = RpeUnit::kMeters;
  RowOptions rows;
  OutageOptions outages;
};

// The evo part: association, alignment, ATE, RPE, KITTI.
struct TrajectoryMetrics {
  Association association;
  Trajectory gt_matched;   // associated truth poses
  Trajectory est_matched;  // associated estimate poses, as given
  Trajectory est_aligned;  // est_matched after the alignment
  Similarity alignment;
  AlignmentCondition condition;  // of the alignment used
  reports::AteBlock ate;
  reports::AteBlock ate_anchored;  // est_matched as given (no alignment)
  reports::RpeBlock rpe;
  reports::KittiBlock kitti;
};

// Throws glio::InputError when fewer than 3 pairs match or the positions are degenerate. The
// condition of the alignment is measured, never thrown: an ill-conditioned one is a warning.
TrajectoryMetrics EvaluateTrajectories(const Trajectory& gt,
                                       const Trajectory& est,
                                       const MetricsOptions& options);

// What the run gives the metrics of one mode. Truth and estimate must be in the same frame,
// the orchard frame of the world (the harness maps the estimate from W with the start pose).
struct RunInputs {
  std::string mode = "glio";
  std::optional<ModeTraits> traits;  // empty: TraitsOf(mode)
  const Trajectory* truth = nullptr;
  const Trajectory* estimate = nullptr;
  const std::vector<worlds::Lane>* lanes = nullptr;  // may be null (no row scores)
  std::vector<GnssEpochRecord> gnss;                 // in time order
  std::vector<OutageInterval> scheduled_outages;     // from the scenario's gnss.outages
  std::vector<double> scan_ms;                       // fusion time per scan
  double wall_s = 0.0;
  double sim_s = 0.0;
};

struct RunMetrics {
  reports::ModeReport report;             // timing and faults filled as far as known
  std::vector<reports::ErrorRow> errors;  // rows of errors.csv for this mode
  std::vector<OutageInterval> outages;    // the intervals that were scored
  TrajectoryMetrics trajectory;
};

RunMetrics ComputeRunMetrics(const RunInputs& inputs, const MetricsOptions& options);

// RPE translation quartiles over 10, 20, 50 and 100 m of path (those with >= 1 pair), of an
// associated estimate (gt[i] with est[i]).
std::vector<reports::RpeSegment> ComputeRpeSegments(const Trajectory& gt, const Trajectory& est);

// The alignment block of a report from the measured condition.
reports::AlignmentBlock ToAlignmentBlock(const AlignmentCondition& c);

}  // namespace metrics
