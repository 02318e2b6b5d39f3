// The summary of a sweep folder: sweep.csv (one row per run and mode), sweep.png (max error and
// recovery time against the first varied key, median with percentile bands per mode) and
// index.html, from the report.json of every complete run.
#pragma once

#include <string>
#include <vector>

#include "harness/sweep.h"
#include "reports/html.h"

namespace harness {

// One row per grid point and mode (the rows of its seeds): median and 10-90 % of the headline
// ATE and the worst outage error, median recovery over the seeds that recovered, seeds passed.
std::vector<reports::SweepGridRow> SweepGridRows(const std::vector<reports::SweepRow>& rows);

struct SweepSummary {
  int rows = 0;                           // of sweep.csv
  std::vector<std::string> failed_modes;  // "runs/<name> <mode>" of each mode that missed a check
};

// Writes the files; the failed modes are those of sweep.csv's passed = 0 rows, so the terminal,
// sweep.csv and index.html give one verdict per mode.
SweepSummary WriteSweepReport(const SweepPlan& plan,
                              const std::string& out_dir,
                              const std::string& title);

struct CollectOutcome {
  std::string title;
  int total = 0;  // runs of the plan
  SweepSummary summary;
  std::vector<std::string> missing;  // runs without a complete report.json
};

// Aggregates a sweep folder whose runs were produced elsewhere (another cluster, copied back):
// the plan from its sweep.json, the checks of a local sweep (a run counts only with a complete
// report.json), plus each report's seed against the plan's. Throws glio::InputError naming the file
// when sweep.json is missing or malformed or a report belongs to another run.
CollectOutcome CollectSweep(const std::string& out_dir);

}  // namespace harness
