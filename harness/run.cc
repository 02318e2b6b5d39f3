// A run folder holds everything measured in one frame, the orchard frame of the world: the
// estimates are anchored there by their first pose (metrics/metrics_anchor.h, AnchorToTruth).
#include "harness/run.h"

#include <fmt/format.h>

#include <filesystem>
#include <iterator>
#include <nlohmann/json.hpp>

#include "feed/core_counts.h"
#include "harness/fault_scores.h"
#include "harness/progress.h"
#include "harness/run_images.h"
#include "harness/scenario_loader.h"
#include "harness/score.h"
#include "metrics/metrics.h"
#include "replay/gnss_frame.h"
#include "reports/git_commit.h"
#include "reports/run_folder.h"

namespace harness {

namespace fs = std::filesystem;

namespace {

// The metrics of one mode of the loop; a built-in core's counters and fault scores too. An
// in-process estimator that cannot be scored (fewer than 3 poses near the truth in time) is a
// failed mode with the reason, not a failed run.
metrics::RunMetrics ScoreModeRun(const LoopResult& loop,
                                 const ModeRun& run,
                                 const std::vector<metrics::OutageInterval>& scheduled,
                                 std::vector<std::string>* failed_checks) {
  metrics::RunInputs inputs;
  inputs.mode = run.mode;
  inputs.truth = &loop.truth;
  inputs.estimate = &run.estimate_orchard;
  inputs.lanes = &loop.world.lanes;
  inputs.gnss = run.gnss;
  inputs.scheduled_outages = scheduled;
  inputs.scan_ms = run.scan_ms;
  inputs.wall_s = loop.wall_s;
  inputs.sim_s = loop.sim_s;
  if (!run.core_mode) {
    try {
      return metrics::ComputeRunMetrics(inputs, metrics::MetricsOptions{});
    } catch (const glio::InputError& e) {
      metrics::RunMetrics failed;
      failed.report.failure = e.what();
      failed.report.passed = false;
      return failed;
    }
  }
  metrics::RunMetrics m = metrics::ComputeRunMetrics(inputs, metrics::MetricsOptions{});
  // In the GNSS frame, through the core's own T_W_G: no anchor, no alignment (replay/gnss_frame.h).
  m.report.ate_gnss_frame = replay::GnssFrameAte(loop.truth, run.estimate_gnss_frame);
  feed::FillCoreCounts(run.faults, run.gnss_counts, run.records, &m.report);
  // Injected faults beside what the core counted, with error and recovery per fault.
  AddInjectionReport(loop.injected, run.faults_detected, m.errors, run.mode, *run.core_mode,
                     &m.report.faults.json(), failed_checks);
  return m;
}

}  // namespace

bool ModeFailed(const std::string& mode, const std::vector<std::string>& failed_checks) {
  const std::string prefix = mode + ": ";
  for (const std::string& f : failed_checks) {
    if (f.compare(0, prefix.size(), prefix) == 0) return true;
  }
  return false;
}

nlohmann::ordered_json CheckExpect(const std::string& mode,
                                   const Expect& expect,
                                   const reports::ModeReport& report,
                                   std::vector<std::string>* failed) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  const auto check = [&](const char* key, double limit, double value, bool ok) {
    nlohmann::ordered_json c;
    c["max"] = limit;
    c["value"] = value;
    c["passed"] = ok;
    j[key] = c;
    if (!ok)
      failed->push_back(fmt::format("{}: {} = {:.4g} exceeds {:.4g}", mode, key, value, limit));
  };
  // The headline ATE: anchored for modes that use GNSS, aligned for the others.
  if (expect.ate_trans_rmse_m_max >= 0.0) {
    const double v = report.Headline().trans_m.rmse;
    check("ate_trans_rmse_m_max", expect.ate_trans_rmse_m_max, v, v <= expect.ate_trans_rmse_m_max);
  }
  if (expect.ate_rot_rmse_deg_max >= 0.0) {
    const double v = report.Headline().rot_deg.rmse;
    check("ate_rot_rmse_deg_max", expect.ate_rot_rmse_deg_max, v, v <= expect.ate_rot_rmse_deg_max);
  }
  if (expect.row_switches_max >= 0) {
    const double v = report.row_switches.count;
    check("row_switches_max", expect.row_switches_max, v, v <= expect.row_switches_max);
  }
  if (expect.outage_max_error_m_max >= 0.0) {
    double worst = 0.0;
    for (const reports::OutageScore& o : report.gnss_outages)
      worst = std::max(worst, o.max_error_m);
    check("outage_max_error_m_max", expect.outage_max_error_m_max, worst,
          worst <= expect.outage_max_error_m_max);
  }
  if (expect.recovery_s_max >= 0.0) {
    // Canopy outages at the run's end cannot recover within it: only scheduled ones count, and
    // only where recovery is scored (modes that use GNSS).
    double worst = 0.0;
    bool never = false;
    for (const reports::OutageScore& o : report.gnss_outages) {
      if (o.cause != "scheduled" || !o.recovery_scored) continue;
      if (!o.recovery_s) {
        never = true;
      } else {
        worst = std::max(worst, *o.recovery_s);
      }
    }
    check("recovery_s_max", expect.recovery_s_max, never ? -1.0 : worst,
          !never && worst <= expect.recovery_s_max);
  }
  return j;
}

namespace {

std::string ProgressFile(const std::string& out_dir) {
  return (fs::path(out_dir) / kRunProgressFile).string();
}

// The loop, with a progress bar in sim seconds.
LoopResult RunWithProgress(const Scenario& scenario,
                           const RunOptions& options,
                           const std::vector<std::string>& modes) {
  Progress progress("run " + scenario.name, scenario.duration_s, "sim s");
  LoopOptions loop_options;
  loop_options.modes.clear();
  for (const std::string& name : modes) loop_options.modes.push_back(ParseMode(name));
  loop_options.in_process = options.in_process;
  // progress.txt ("sim_s_done sim_s_total"), about once a wall second, lets a sweep show the
  // progress within its running children; it is removed when the folder is written.
  const std::string progress_file = ProgressFile(options.out_dir);
  double last_written_s = -1.0;
  loop_options.on_progress = [&](double sim_t, double wall_s) {
    if (!options.quiet) {
      progress.Update(sim_t, fmt::format("RTF {:.1f}x", wall_s > 0 ? sim_t / wall_s : 0.0));
    }
    if (wall_s - last_written_s >= 1.0) {
      last_written_s = wall_s;
      reports::WriteFileAtomic(progress_file,
                               fmt::format("{:.3f} {:.3f}\n", sim_t, scenario.duration_s));
    }
  };
  LoopResult loop = RunLoop(scenario, loop_options);
  reports::WriteFileAtomic(
      progress_file, fmt::format("{:.3f} {:.3f}\n", scenario.duration_s, scenario.duration_s));
  if (!options.quiet) {
    progress.Finish(fmt::format("RTF {:.1f}x", loop.sim_s / std::max(loop.wall_s, 1e-9)));
  }
  return loop;
}

// Metrics of every mode, against the same truth, and the scenario's own thresholds. Returns
// every mode's error rows.
std::vector<reports::ErrorRow> ScoreRun(const Scenario& scenario, RunOutcome* outcome_ptr) {
  RunOutcome& outcome = *outcome_ptr;
  const LoopResult& loop = outcome.loop;
  reports::RunReport& report = outcome.report;
  report.scenario = scenario.name;
  report.seed = scenario.seed;
  report.git = reports::GitCommit();
  const std::vector<metrics::OutageInterval> scheduled = ScheduledOutages(scenario);
  std::vector<reports::ErrorRow> all_errors;
  for (const ModeRun& run : loop.modes) {
    metrics::RunMetrics m = ScoreModeRun(loop, run, scheduled, &outcome.failed_checks);
    all_errors.insert(all_errors.end(), std::make_move_iterator(m.errors.begin()),
                      std::make_move_iterator(m.errors.end()));
    report.runs.emplace_back(run.mode, std::move(m.report));
  }

  // The scenario's own thresholds.
  report.expect.json() = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < report.runs.size(); ++i) {
    auto& [mode, r] = report.runs[i];
    if (!loop.modes[i].core_mode) {  // the user's estimator: no thresholds of ours
      r.passed = r.failure.empty();
      if (!r.passed) outcome.failed_checks.push_back(mode + ": " + r.failure);
      continue;
    }
    nlohmann::ordered_json checks =
        CheckExpect(mode, scenario.expect.For(mode), r, &outcome.failed_checks);
    if (!checks.empty()) report.expect.json()[mode] = checks;
    r.passed = !ModeFailed(mode, outcome.failed_checks);
  }
  report.passed = outcome.failed_checks.empty();
  return all_errors;
}

// The run folder: scene.png first (index.html links it), then reports::WriteRunFolder, which
// writes report.json last so that a complete report.json marks a finished run.
void WriteRun(const Scenario& scenario,
              const RunOptions& options,
              const RunOutcome& outcome,
              std::vector<reports::ErrorRow> all_errors) {
  const LoopResult& loop = outcome.loop;
  if (!loop.injected.empty()) WriteFaultTruth(options.out_dir, loop.injected, loop.fault_events);
  if (options.images) WriteRunImages(scenario, outcome, options.out_dir);
  reports::RunFolder folder;
  folder.report = outcome.report;
  folder.truth = loop.truth;
  for (const ModeRun& run : loop.modes) {
    if (!run.estimate_orchard.empty())
      folder.estimates.emplace_back(run.mode, run.estimate_orchard);
  }
  folder.gnss = loop.fixes;
  folder.errors = std::move(all_errors);
  folder.scenario_yaml = ScenarioToYaml(scenario);
  reports::WriteRunFolder(options.out_dir, folder, options.images ? &loop.world : nullptr);
}

}  // namespace

RunOutcome RunScenario(const Scenario& scenario, const RunOptions& options) {
  RunOutcome outcome;
  const std::vector<std::string> modes = options.modes.empty() ? scenario.modes : options.modes;
  fs::create_directories(options.out_dir);
  outcome.loop = RunWithProgress(scenario, options, modes);
  std::vector<reports::ErrorRow> all_errors = ScoreRun(scenario, &outcome);
  WriteRun(scenario, options, outcome, std::move(all_errors));
  fs::remove(ProgressFile(options.out_dir));
  const LoopResult& loop = outcome.loop;
  const reports::RunReport& report = outcome.report;
  if (!options.quiet) {
    std::fputs(FormatSummaryTable(report).c_str(), stdout);
    for (const std::string& f : outcome.failed_checks) std::printf("FAILED %s\n", f.c_str());
    std::printf("wrote %s (%.1f s sim in %.1f s wall, %.1fx real time)\n", options.out_dir.c_str(),
                loop.sim_s, loop.wall_s, loop.sim_s / std::max(loop.wall_s, 1e-9));
  }
  return outcome;
}

}  // namespace harness
