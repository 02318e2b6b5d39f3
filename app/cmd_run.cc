// glio run: simulate a scenario and fuse its sensor data in the loop, writing a run folder;
// --print-config prints the fully merged scenario as YAML; --sim-only writes the sensor data.
#include <tbb/global_control.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "app/cli_common.h"
#include "harness/external.h"
#include "harness/loop.h"
#include "harness/progress.h"
#include "harness/run.h"
#include "harness/scenario_loader.h"
#include "harness/sim_export.h"

namespace app {
namespace {

struct RunArgs {
  ScenarioArgs scenario;
  std::string out_dir;
  std::string mode;
  bool print_config = false;
  bool sim_only = false;
  bool quiet = false;
  bool no_images = false;
  int threads = 0;
  ExternalArgs external;
};

// Runs the --external commands on the recorded run and adds them to the folder; prints what
// each did and the table with them. Returns the number that failed.
int RunExternals(const RunArgs& args, const harness::Scenario& scenario, const std::string& out) {
  std::vector<harness::ExternalEstimator> estimators;
  for (const std::string& spec : args.external.specs)
    estimators.push_back(harness::ParseExternal(spec));
  if (estimators.empty()) return 0;
  harness::ExternalOptions options;
  options.dataset_format = args.external.format;
  options.time_limit_s = args.external.time_limit_s;
  if (!args.quiet)
    std::printf("recording the run for %zu external estimator(s)\n", estimators.size());
  const std::vector<harness::ExternalResult> results =
      harness::RunExternalEstimators(scenario, out, estimators, options);
  int failed = 0;
  for (const harness::ExternalResult& r : results) {
    if (!r.failure.empty()) {
      ++failed;
      std::printf("FAILED %s: %s\n", r.name.c_str(), r.failure.c_str());
    } else if (!args.quiet) {
      std::printf("%s: exit 0 in %.1f s, scored\n", r.name.c_str(), r.wall_s);
    }
  }
  if (!args.quiet) {
    std::fputs(harness::FormatSummaryTable(reports::ReadRunReport(out + "/report.json")).c_str(),
               stdout);
  }
  return failed;
}

std::vector<std::string> ModesOf(const std::string& mode, const harness::Scenario& scenario) {
  if (mode.empty()) return scenario.modes;
  if (mode == "all") return {"glio", "lio", "lo", "gnss"};
  harness::ParseMode(mode);  // throws glio::InputError on an unknown name
  return {mode};
}

void Run(const RunArgs& args) {
  const harness::Scenario scenario = LoadScenarioArgs(args.scenario);
  if (args.print_config) {
    std::cout << harness::ScenarioToYaml(scenario);
    return;
  }
  std::optional<tbb::global_control> threads;
  if (args.threads > 0) {
    threads.emplace(tbb::global_control::max_allowed_parallelism,
                    static_cast<std::size_t>(args.threads));
  }
  const std::string out = args.out_dir.empty() ? "runs/" + scenario.name : args.out_dir;
  PrepareOutputFolder(out, args.out_dir.empty() ? "run folder" : "--out");
  if (args.sim_only) {
    harness::Progress progress("simulate " + scenario.name, scenario.duration_s, "sim s");
    harness::SimExportSummary summary;
    std::string error;
    const harness::SimProgressFn on_progress = [&](double t, double) {
      if (!args.quiet) progress.Update(t);
    };
    if (!harness::WriteSimOnly(scenario, out, on_progress, &summary, &error)) {
      throw glio::InputError("glio run --sim-only: " + error, 1);
    }
    if (!args.quiet) {
      progress.Finish();
      std::printf(
          "wrote %s: %d IMU samples, %d scans (%lld points), %d GNSS fixes; %.1f s sim "
          "in %.1f s wall (%.1fx real time)\n",
          out.c_str(), summary.imu_samples, summary.scans, summary.points, summary.gnss_fixes,
          summary.sim_s, summary.wall_s, summary.sim_s / std::max(summary.wall_s, 1e-9));
    }
    return;
  }
  harness::RunOptions options;
  options.out_dir = out;
  options.modes = ModesOf(args.mode, scenario);
  options.quiet = args.quiet;
  options.images = !args.no_images;
  // Externals are parsed before the run: a bad --external is exit 2 before any simulation.
  for (const std::string& spec : args.external.specs) harness::ParseExternal(spec);
  const harness::RunOutcome outcome = harness::RunScenario(scenario, options);
  const int external_failed = RunExternals(args, scenario, out);
  if (external_failed > 0) {
    throw glio::InputError("glio run: " + std::to_string(external_failed) +
                               " external estimator(s) failed (see " + out + "/external/)",
                           1);
  }
  if (!outcome.report.passed) {
    throw glio::InputError("glio run: " + std::to_string(outcome.failed_checks.size()) +
                               " expectation(s) of the scenario missed (see " + out +
                               "/report.json)",
                           1);
  }
}

}  // namespace

void RegisterRun(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd =
      app.add_subcommand("run", "Simulate a scenario and fuse it in the loop; write a run folder");
  AddScenarioArgs(cmd, &args->scenario, /*path_required=*/false);
  cmd->add_option("--out", args->out_dir, "Run folder to write (default: runs/<scenario name>)")
      ->type_name("DIR");
  cmd->add_option("--mode", args->mode,
                  "Fusion mode(s): glio, lio, lo, gnss (GNSS only, IMU-propagated), or all (the "
                  "four on the same sensor data); "
                  "default: the scenario's run.modes")
      ->check(CLI::IsMember({"glio", "lio", "lo", "gnss", "all"}));
  cmd->add_flag("--print-config", args->print_config,
                "Print the fully merged scenario (file + --set + --seed) as YAML and exit");
  cmd->add_flag(
      "--sim-only", args->sim_only,
      "Only simulate: write the KITTI-style folder of glio record --format kitti (no fusion)");
  cmd->add_option("--threads", args->threads, "Worker threads (default: all cores)")
      ->check(CLI::Range(1, 256));
  cmd->add_flag("--quiet", args->quiet, "No progress bar and no summary table");
  cmd->add_flag("--no-scene", args->no_images, "Skip the off-screen 3-D render (scene.png)");
  AddExternalArgs(cmd, &args->external);
  cmd->callback([args] { Run(*args); });
}

}  // namespace app
