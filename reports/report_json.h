// report.json (schema "glio.report/1"): every figure of a run, the same keys for every command
// that scores (glio run, replay, sweep, eval). Plain structs the harness fills, a writer with a
// stable key order (atomic: temp file + rename) and a reader, so sweeps can read runs back. The
// keys are declared once, in reports/report_schema.h; writer and reader are derived from it.
#pragma once

#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/input_error.h"
#include "reports/json_value.h"

namespace reports {

inline constexpr const char* kReportSchema = "glio.report/1";

// Summary statistics of a list of errors (evo's get_all_statistics; std divides by n).
struct Stats {
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double std = 0.0;
  double min = 0.0;
  double max = 0.0;
  int n = 0;  // number of values; all other fields are 0 when n == 0
};

// Absolute trajectory error. JSON: {"trans": Stats, "rot_deg": Stats}.
struct AteBlock {
  Stats trans_m;
  Stats rot_deg;
};

// Relative pose error. JSON: {"trans", "rot_deg", "delta", "unit"}.
struct RpeBlock {
  Stats trans_m;
  Stats rot_deg;
  double delta = 1.0;
  std::string unit = "m";  // "f" (frames) or "m" (metres)
};

// RPE translation errors over one path length (rpg_trajectory_evaluation's box plots): the
// quartiles of |translation error| of the pose pairs `length_m` apart along the estimate's path
// (evo's pair choice, metrics/metrics_rpe.h).
// JSON: {"length_m", "n", "min", "q1", "median", "q3", "max"}.
struct RpeSegment {
  double length_m = 0.0;
  int n = 0;
  double min = 0.0, q1 = 0.0, median = 0.0, q3 = 0.0, max = 0.0;
};

// KITTI odometry figures; empty optionals (JSON null) when no 100 m segment fits.
struct KittiBlock {
  std::optional<double> t_err_pct;
  std::optional<double> r_err_deg_per_100m;
  int segments = 0;
};

// How well the matched positions determined the alignment's rotation (metrics/metrics_align.h).
// JSON: {"singular_values", "spread_ratio", "ill_conditioned", "warning"}.
struct AlignmentBlock {
  std::vector<double> singular_values;  // of the alignment's cross-covariance, m^2, descending
  double spread_ratio = 1.0;            // sqrt(d1 / d0) (se3/sim3), 1 otherwise
  bool ill_conditioned = false;
  std::string warning;  // empty when well conditioned
};

// A period of >= 0.5 s in the rows during which the estimate is nearer another lane's centre
// line than the truth's lane.
struct RowSwitchEvent {
  double t_start_s = 0.0;
  double t_end_s = 0.0;
  int true_row = -1;         // lane index of the truth
  int est_row = -1;          // lane index of the estimate
  bool at_headland = false;  // within the headland-transition window of a row entry/exit
};

// JSON: {"count", "events", "headland_count", "row_correct_fraction", "lateral_err_m"}.
struct RowSwitchBlock {
  int count = 0;
  std::vector<RowSwitchEvent> events;
  int headland_count = 0;             // events at headland transitions (part of count)
  double row_correct_fraction = 1.0;  // share of in-row poses whose estimated lane is true
  Stats lateral_err_m;                // |cross-track error| of the in-row poses
};

// One GNSS outage (scheduled, or >= 2 s of no usable fix caused by the canopy).
struct OutageScore {
  double start_s = 0.0;
  double duration_s = 0.0;
  double max_error_m = 0.0;            // max translation error during the outage
  double error_at_end_m = 0.0;         // at GNSS return
  std::optional<double> recovery_s;    // null: never recovered (a failure when scored)
  std::string cause = "scheduled";     // "scheduled" | "canopy" | "none" (a 0 s outage)
  double pre_rmse_m = 0.0;             // RMSE over the window before the outage
  double recovery_threshold_m = 0.10;  // max(2 * pre_rmse_m, floor of return_status)
  std::string return_status = "none";  // the receiver state of the first usable fix after it
  bool recovery_scored = true;         // false: the mode uses no GNSS, or there was no outage
};

// GNSS epochs by receiver state, and the fusion core's health-check decisions.
struct GnssCounts {
  int epochs = 0;
  int fixed = 0;
  int float_ = 0;  // JSON key "float"
  int single = 0;
  int none = 0;
  int accepted = 0;
  int rejected = 0;
};

// JSON: {"scan_ms": {"median", "p95", "max"}, "wall_s", "sim_s", "realtime_factor"}.
struct TimingBlock {
  double scan_ms_median = 0.0;
  double scan_ms_p95 = 0.0;
  double scan_ms_max = 0.0;
  double wall_s = 0.0;
  double sim_s = 0.0;
  double realtime_factor = 0.0;
};

// JSON: {"local_map_mb": {"max", "final"}, "keyframe_map_mb", "keyframes"}: the core's local map
// S (bounded) and keyframe map M (grows with the distance driven).
struct MemoryBlock {
  double local_map_mb_max = 0.0;
  double local_map_mb_final = 0.0;
  double keyframe_map_mb = 0.0;
  int keyframes = 0;
};

// Everything measured for one fusion mode of a run.
struct ModeReport {
  AteBlock ate;           // after the `align` alignment
  AteBlock ate_anchored;  // no alignment: the estimate starts on the truth
  // A built-in core that uses GNSS: no anchor either, the estimate in the GNSS frame through the
  // core's own T_W_G (replay/gnss_frame.h); absent for the others.
  std::optional<AteBlock> ate_gnss_frame;
  std::string align = "se3";
  AlignmentBlock alignment;
  std::string headline = "aligned";  // "anchored" for modes that use GNSS, else "aligned"
  RpeBlock rpe;
  std::vector<RpeSegment> rpe_segments;  // 10, 20, 50, 100 m where the path is long enough
  KittiBlock kitti;
  double drift_pct_per_100m = 0.0;
  RowSwitchBlock row_switches;
  std::vector<OutageScore> gnss_outages;
  GnssCounts gnss;
  TimingBlock timing;
  MemoryBlock memory;
  JsonValue faults;       // a JSON object (feed/core_counts.h, harness/fault_scores.h)
  int matched_poses = 0;  // associated truth/estimate pairs the metrics used
  bool passed = true;     // this mode met every check of the scenario for it
  std::string failure;    // non-empty: the estimator failed (why); no figures were measured

  // The headline ATE: ate_anchored or ate.
  const AteBlock& Headline() const { return headline == "anchored" ? ate_anchored : ate; }
};

struct RunReport {
  std::string schema = kReportSchema;
  std::string scenario;
  std::uint64_t seed = 0;
  std::string git;
  std::vector<std::pair<std::string, ModeReport>> runs;  // in mode order
  JsonValue expect;  // a JSON object: the expect: checks of each mode that has them
  bool passed = true;

  // The mode's report, or nullptr.
  const ModeReport* Find(const std::string& mode) const;
};

// JSON conversion of the pieces (also used by `glio eval` for its top-level block); the callers
// include nlohmann/json.hpp.
nlohmann::ordered_json ToJson(const Stats& s);
nlohmann::ordered_json ToJson(const AteBlock& b);
nlohmann::ordered_json ToJson(const RpeBlock& b);
nlohmann::ordered_json ToJson(const KittiBlock& b);
nlohmann::ordered_json ToJson(const AlignmentBlock& b);
nlohmann::ordered_json ToJson(const ModeReport& m);
nlohmann::ordered_json ToJson(const RunReport& r);

// Throws glio::InputError (exit code 2) with `where` and the key path on a missing or mistyped
// key.
RunReport RunReportFromJson(const nlohmann::ordered_json& j, const std::string& where);

// The JSON text WriteRunReport writes (2-space indent, trailing newline).
std::string FormatRunReport(const RunReport& report);
// Writes report.json atomically (temp file + rename): a complete file or none.
void WriteRunReport(const std::string& path, const RunReport& report);
// Reads a report.json; throws glio::InputError naming the file on bad JSON or schema.
RunReport ReadRunReport(const std::string& path);

}  // namespace reports
