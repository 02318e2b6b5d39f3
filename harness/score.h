// Scoring estimates that did not come from the built-in loop (`glio score`, `glio run
// --external`): an estimate is anchored at its first pose on the run's truth, scored with every
// metric of a built-in mode (ATE anchored and aligned, RPE, KITTI, drift, rows, outages) and
// added to the run folder, whose images and page are then redrawn.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "harness/scenario.h"
#include "metrics/metrics.h"
#include "reports/run_folder.h"
#include "worlds/world.h"

namespace harness {

// An estimate to add. `failure` set: the estimator failed (its reason); it is listed as a failed
// mode with no figures rather than scored.
struct ExtraEstimate {
  std::string name;
  reports::Trajectory trajectory;  // any frame: anchored on the truth by its first pose
  std::optional<std::string> failure;
};

// What the folder's files give the metrics: the scenario (outages, lanes) and GNSS epochs.
struct FolderContext {
  std::optional<Scenario> scenario;            // from scenario.yaml, when present
  std::optional<worlds::World> world;          // regenerated from it (lanes, map underlay)
  std::vector<metrics::GnssEpochRecord> gnss;  // from gnss_fixes.csv, no health decisions
  std::vector<metrics::OutageInterval>
      scheduled;  // the scenario's gnss.outages (0 s ones included)
};

// Reads scenario.yaml and gnss_fixes.csv of a run folder already read into `folder`.
// Throws glio::InputError naming the file.
FolderContext ReadFolderContext(const std::string& dir, const reports::RunFolder& folder);

// The scenario's scheduled outages as scored intervals (a 0 s one included: cause "none").
std::vector<metrics::OutageInterval> ScheduledOutages(const Scenario& scenario);

// Adds (or replaces, by name) the estimates in the run folder `dir`: report.json, the est files,
// errors.csv, trajectory.png, errors.png and index.html. Returns the names of the estimates that
// failed (given as failed, or unscorable: fewer than 3 poses matching the truth in time), each
// with its reason. The report's `passed` becomes false when one did.
std::vector<std::pair<std::string, std::string>> AddEstimatesToRunFolder(
    const std::string& dir, const std::vector<ExtraEstimate>& estimates);

}  // namespace harness
