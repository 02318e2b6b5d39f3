// index.html of a run folder and of a sweep folder: self-contained pages (inline CSS, relative
// image paths, no external assets) with the summary table, the figures and the scenario.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "reports/report_json.h"

namespace reports {

struct RunPage {
  RunReport report;
  std::vector<std::string> images;  // relative paths, in display order (missing ones skipped)
  std::string scenario_yaml;        // shown verbatim; may be empty
  std::vector<std::string> files;   // other files of the folder to link (gt.tum, errors.csv...)
};

std::string RenderRunHtml(const RunPage& page);

// One row of sweep.csv: the varied values, seed, mode and the headline scores.
struct SweepRow {
  std::string run_dir;                                      // relative to the sweep folder
  std::vector<std::pair<std::string, std::string>> values;  // key=value of the varied keys
  std::uint64_t seed = 0;
  std::string mode;
  std::string headline = "aligned";  // which ATE is the mode's headline: anchored | aligned
  double ate_anchored_trans_rmse_m = 0.0;
  double ate_anchored_rot_rmse_deg = 0.0;
  std::string align = "se3";
  double ate_trans_rmse_m = 0.0;  // aligned
  double ate_rot_rmse_deg = 0.0;  // aligned (not meaningful when alignment_ill_conditioned)
  bool alignment_ill_conditioned = false;
  int row_switches = 0;
  double max_outage_error_m = 0.0;
  std::optional<double> recovery_s;  // of the first outage
  bool recovery_scored = true;       // false: the mode uses no GNSS (or no outage): "n/a"
  bool passed = true;                // this mode's checks
  // report.json's ate_gnss_frame (a GLIO core that uses GNSS); empty for the others.
  std::optional<double> ate_gnss_frame_trans_rmse_m;
};

// One grid point and mode over its seeds: median and 10-90 % of the headline ATE and of the
// worst outage error, recovery where scored, and how many seeds passed.
struct SweepGridRow {
  std::vector<std::pair<std::string, std::string>> values;
  std::string mode;
  int seeds = 0;
  int passed = 0;
  double ate_median_m = 0.0, ate_p10_m = 0.0, ate_p90_m = 0.0;
  double outage_median_m = 0.0, outage_p10_m = 0.0, outage_p90_m = 0.0;
  std::optional<double> recovery_median_s;  // over the seeds that recovered; null: none did
  int recovered = 0;                        // seeds whose recovery was scored and happened
  bool recovery_scored = true;
  // The GNSS-frame ATE's median over the seeds that have one (a GLIO core that uses GNSS).
  std::optional<double> ate_gnss_frame_median_m;
};

struct SweepPage {
  std::string title;
  std::vector<SweepGridRow> grid;  // per grid point and mode
  std::vector<SweepRow> rows;
  std::vector<std::string> images;  // e.g. sweep.png
};

std::string RenderSweepHtml(const SweepPage& page);

// sweep.csv text: run_dir,<varied keys...>,seed,mode,headline, the anchored and aligned ATE,
// row_switches,max_outage_error_m,recovery_s,passed,ate_gnss_frame_trans_rmse_m (recovery_s
// empty when never recovered, n/a when not scored; the GNSS-frame ATE empty without one).
std::string FormatSweepCsv(const std::vector<SweepRow>& rows);

// Escapes &, <, >, " for HTML text and attributes.
std::string HtmlEscape(const std::string& text);

// Pieces shared by the pages: the <head> with the style sheet and the opening <body>; a number
// with `decimals` (an en dash when not finite); a mode's worst recovery ("never", "n/a" where
// not scored, an en dash without outages); its worst outage error (0 without outages).
std::string HtmlHead(const std::string& title);
std::string HtmlNumber(double v, int decimals);
std::string WorstRecovery(const ModeReport& m);
double WorstOutageError(const ModeReport& m);

}  // namespace reports
