// `glio run`: the loop, the metrics of every mode, the expectations of the scenario and the run
// folder (report.json, gt.tum, est.tum / est_<mode>.tum, gnss.tum, errors.csv, images, HTML).
#pragma once

#include <string>
#include <vector>

#include "harness/loop.h"
#include "harness/scenario.h"
#include "reports/report_json.h"

namespace harness {

// Written into the run folder while the loop runs: "sim_s_done sim_s_total".
inline constexpr const char* kRunProgressFile = "progress.txt";

struct RunOptions {
  std::string out_dir;             // run folder (created)
  std::vector<std::string> modes;  // empty: the scenario's run.modes
  bool quiet = false;              // no progress bar and summary table
  bool images = true;              // scene.png (the OSMesa render) and the orchard underlay
  std::vector<feed::InProcessEstimator>
      in_process;  // the user's estimators, scored beside the modes
};

struct RunOutcome {
  reports::RunReport report;
  LoopResult loop;
  std::vector<std::string> failed_checks;  // "glio: ate_trans_rmse_m 0.12 > 0.05", ...
};

// Runs the scenario in the loop, scores it and writes the run folder. The report's `passed`
// is false when a threshold of the scenario's expect: section is missed.
RunOutcome RunScenario(const Scenario& scenario, const RunOptions& options);

// Checks one mode's report against the scenario's thresholds for that mode; appends a message
// per missed threshold and returns the thresholds as JSON (with the measured values).
nlohmann::ordered_json CheckExpect(const std::string& mode,
                                   const Expect& expect,
                                   const reports::ModeReport& report,
                                   std::vector<std::string>* failed);

// The short table printed at the end of a run (harness/run_table.cc): per mode the anchored and
// the aligned ATE (the headline marked *), RPE, drift, rows, outages and the mode's verdict, then
// one line per ill-conditioned alignment.
std::string FormatSummaryTable(const reports::RunReport& report);

// True when a failed check names `mode` ("mode: ..." as CheckExpect and the fault checks write).
bool ModeFailed(const std::string& mode, const std::vector<std::string>& failed_checks);

}  // namespace harness
