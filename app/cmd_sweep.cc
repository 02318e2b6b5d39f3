// glio sweep: run a scenario over a grid of parameter values and seeds, in parallel child
// processes or as one Slurm job array, resumably; collect sweep.csv, sweep.png and index.html.
#include <fmt/format.h>
#include <unistd.h>

#include <climits>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "app/cli_common.h"
#include "common/input_error.h"
#include "harness/external.h"
#include "harness/progress.h"
#include "harness/scenario_loader.h"
#include "harness/sweep.h"
#include "harness/sweep_manifest.h"
#include "harness/sweep_report.h"
#include "harness/sweep_slurm.h"

namespace app {
namespace {

struct SweepArgs {
  ScenarioArgs scenario;
  std::vector<std::string> vary;
  int seeds = 1;
  int jobs = 0;
  std::string out_dir;
  std::string backend = "local";
  std::string collect_dir;
  harness::SlurmOptions slurm;
  ExternalArgs external;
  std::vector<CLI::Option*> slurm_only;  // the options that only --backend slurm takes
  std::vector<CLI::Option*> grid;        // the options --collect does not take
};

// The plan of the grid; the base scenario and every run's overrides are validated before
// anything runs.
harness::SweepPlan PlanSweep(const SweepArgs& args, const harness::Scenario& base) {
  std::vector<harness::SweepAxis> axes;
  for (const std::string& spec : args.vary) axes.push_back(harness::ParseVary(spec));
  harness::SweepPlan plan =
      harness::BuildSweepPlan(args.scenario.path, args.scenario.sets, axes, args.seeds, base.seed);
  for (const std::string& spec : args.external.specs) {
    harness::ParseExternal(spec);  // exit 2 before anything runs
    plan.run_args.insert(plan.run_args.end(), {"--external", spec});
  }
  if (!args.external.specs.empty()) {
    plan.run_args.insert(plan.run_args.end(),
                         {"--external-format", args.external.format, "--external-time-limit",
                          fmt::format("{}", args.external.time_limit_s)});
  }
  for (const harness::SweepRun& run : plan.runs) {
    std::vector<std::string> sets = plan.base_sets;
    for (const auto& [key, value] : run.sets) sets.push_back(key + "=" + value);
    try {
      harness::LoadScenario(plan.scenario_path, sets, run.seed);
    } catch (const glio::InputError& e) {
      throw glio::InputError(std::string(e.what()) + " (in sweep run " + run.name + ")");
    }
  }
  return plan;
}

// Exit 2 for a combination of options that cannot mean what the user wants.
void CheckOptionCombination(const SweepArgs& args) {
  if (args.backend != "slurm") {
    for (const CLI::Option* o : args.slurm_only) {
      if (o->count() > 0)
        throw glio::InputError("glio sweep: " + o->get_name() + " needs --backend slurm", 2);
    }
  }
  if (args.scenario.path.empty())
    throw glio::InputError("glio sweep: SCENARIO is required (or --collect DIR)", 2);
  // Without --vary the sweep is over seeds alone (one grid point), which needs two seeds or more.
  if (args.vary.empty() && args.seeds < 2)
    throw glio::InputError(
        "glio sweep: nothing to sweep: give --vary KEY=V1,V2,... and/or --seeds K (K >= 2), "
        "or --collect DIR",
        2);
}

harness::SweepOutcome RunOnBackend(const SweepArgs& args,
                                   const harness::SweepPlan& plan,
                                   const harness::SweepOptions& options,
                                   const std::string& title) {
  harness::Progress progress("sweep " + title, static_cast<double>(plan.runs.size()), "runs");
  harness::SweepOutcome outcome;
  if (args.backend == "slurm") {
    harness::SlurmOptions slurm = args.slurm;
    slurm.max_parallel = args.jobs;
    harness::SlurmEvents events;
    events.progress = [&](int done, int, const std::string& extra) {
      progress.Update(done, extra);
    };
    events.message = [](const std::string& line) { std::printf("%s\n", line.c_str()); };
    outcome = harness::RunSlurmSweep(plan, title, options, slurm, events);
  } else {
    outcome = harness::RunSweep(plan, options, [&](double done, int) { progress.Update(done); });
  }
  if (!args.slurm.dry_run) progress.Finish();
  return outcome;
}

// The modes that missed a check, as sweep.csv and index.html mark them (passed = 0, FAIL).
void PrintFailedModes(const harness::SweepSummary& summary) {
  if (summary.failed_modes.empty()) {
    std::printf("every mode of every run met its checks\n");
    return;
  }
  std::printf("%zu mode(s) missed a check (FAIL in sweep.csv and index.html):\n",
              summary.failed_modes.size());
  for (const std::string& m : summary.failed_modes) std::printf("FAIL %s\n", m.c_str());
}

void Sweep(const SweepArgs& args) {
  CheckOptionCombination(args);
  const harness::Scenario base = LoadScenarioArgs(args.scenario);
  const harness::SweepPlan plan = PlanSweep(args, base);

  harness::SweepOptions options;
  options.out_dir = args.out_dir.empty() ? "sweeps/" + base.name : args.out_dir;
  options.glio_exe = SelfExecutable("glio sweep");
  const unsigned cores = std::thread::hardware_concurrency();
  options.jobs = args.jobs > 0 ? args.jobs : static_cast<int>(cores > 0 ? cores : 1);
  PrepareOutputFolder(options.out_dir, args.out_dir.empty() ? "sweep folder" : "--out");

  if (args.backend == "slurm") {
    std::printf("sweep %s: %zu runs (%zu grid points x %d seeds), one Slurm job array -> %s\n",
                base.name.c_str(), plan.runs.size(), plan.runs.size() / plan.seeds.size(),
                args.seeds, options.out_dir.c_str());
  } else {
    std::printf("sweep %s: %zu runs (%zu grid points x %d seeds), %d in parallel -> %s\n",
                base.name.c_str(), plan.runs.size(), plan.runs.size() / plan.seeds.size(),
                args.seeds, options.jobs, options.out_dir.c_str());
  }
  // sweep.json first: a folder whose runs are produced elsewhere can still be collected.
  harness::CheckFolderWritable(options.out_dir);
  harness::WriteSweepPlanFile(plan, base.name, options.out_dir);
  const harness::SweepOutcome outcome = RunOnBackend(args, plan, options, base.name);
  if (args.slurm.dry_run) return;
  const harness::SweepSummary summary = harness::WriteSweepReport(plan, options.out_dir, base.name);
  std::printf("%d runs done (%d already complete), %d failed; sweep.csv has %d rows\n", outcome.ran,
              outcome.skipped, outcome.failed, summary.rows);
  PrintFailedModes(summary);
  for (std::size_t i = 0; i < outcome.failed_runs.size(); ++i) {
    const std::string& name = outcome.failed_runs[i];
    std::printf("FAILED %s: %s (see %s/runs/%s/run.log)\n", name.c_str(),
                outcome.failed_reasons[i].c_str(), options.out_dir.c_str(), name.c_str());
  }
  if (outcome.failed > 0) {
    throw glio::InputError("glio sweep: " + std::to_string(outcome.failed) + " run(s) failed", 1);
  }
}

void Collect(const SweepArgs& args) {
  for (const CLI::Option* o : args.grid) {
    if (o->count() > 0)
      throw glio::InputError("glio sweep: --collect takes no " + o->get_name(), 2);
  }
  if (!std::filesystem::is_directory(args.collect_dir)) {
    throw glio::InputError("glio sweep: --collect " + args.collect_dir + ": not a folder", 2);
  }
  const harness::CollectOutcome outcome = harness::CollectSweep(args.collect_dir);
  std::printf("collected %s: %d of %d runs complete; sweep.csv has %d rows\n",
              outcome.title.c_str(), outcome.total - static_cast<int>(outcome.missing.size()),
              outcome.total, outcome.summary.rows);
  PrintFailedModes(outcome.summary);
  for (const std::string& name : outcome.missing) {
    std::printf("MISSING %s (no complete %s/runs/%s/report.json)\n", name.c_str(),
                args.collect_dir.c_str(), name.c_str());
  }
  if (!outcome.missing.empty()) {
    throw glio::InputError(
        "glio sweep --collect: " + std::to_string(outcome.missing.size()) + " run(s) missing", 1);
  }
}

// The options of --backend slurm (each also listed in args->slurm_only).
void AddSlurmOptions(CLI::App* cmd, SweepArgs* args) {
  harness::SlurmOptions& s = args->slurm;
  auto& only = args->slurm_only;
  only.push_back(cmd->add_option("--cpus-per-task", s.cpus_per_task,
                                 "Slurm: CPUs of each array task, also its runs' --threads")
                     ->check(CLI::Range(1, 1024)));
  only.push_back(cmd->add_option("--time", s.time, "Slurm: time limit of each task (sbatch --time)")
                     ->type_name("TIME"));
  only.push_back(cmd->add_option("--mem", s.mem, "Slurm: memory of each task (sbatch --mem)")
                     ->type_name("SIZE"));
  only.push_back(
      cmd->add_option("--partition", s.partition, "Slurm: partition")->type_name("NAME"));
  only.push_back(cmd->add_option("--account", s.account, "Slurm: account")->type_name("NAME"));
  only.push_back(cmd->add_option("--qos", s.qos, "Slurm: quality of service")->type_name("NAME"));
  only.push_back(cmd->add_option("--sbatch-arg", s.sbatch_args,
                                 "Slurm: one more sbatch flag, e.g. --sbatch-arg=--exclusive "
                                 "(repeatable; written as an #SBATCH line)")
                     ->type_name("FLAG")
                     ->allow_extra_args(false));
  only.push_back(cmd->add_option("--retries", s.retries,
                                 "Slurm: resubmit a failed or killed task up to K times "
                                 "(not a cancelled one)")
                     ->type_name("K")
                     ->check(CLI::Range(0, 100)));
  only.push_back(cmd->add_flag("--slurm-dry-run", s.dry_run,
                               "Slurm: write manifest.tsv and slurm/array.sh, print the sbatch "
                               "command, submit nothing"));
}

}  // namespace

void RegisterSweep(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Run a parameter sweep over a scenario (resumable, with progress)");
  AddScenarioArgs(cmd, &args->scenario, /*path_required=*/true);
  // Required unless --collect: checked in Sweep().
  cmd->get_option("scenario")->required(false);
  args->grid.push_back(cmd->get_option("scenario"));
  args->grid.push_back(cmd->get_option("--set"));
  args->grid.push_back(cmd->get_option("--seed"));
  args->grid.push_back(cmd->add_option("--vary", args->vary,
                                       "A key and its values, e.g. --vary "
                                       "gnss.outages.0.duration_s=10,30,60 (repeatable: the grid "
                                       "is the product; none: the scenario itself, over --seeds)")
                           ->type_name("KEY=V1,V2,...")
                           ->expected(1)
                           ->take_all());
  args->grid.push_back(
      cmd->add_option("--seeds", args->seeds, "Seeds per grid point (seed, seed+1, ...)")
          ->check(CLI::Range(1, 10000)));
  args->grid.push_back(cmd->add_option("-j,--jobs", args->jobs,
                                       "Runs in parallel (default: the number of cores; Slurm: "
                                       "tasks at once, the %P of --array, default no limit)")
                           ->check(CLI::Range(1, 256)));
  args->grid.push_back(
      cmd->add_option("--out", args->out_dir, "Sweep folder (default: sweeps/<scenario name>)")
          ->type_name("DIR"));
  args->grid.push_back(cmd->add_option("--backend", args->backend,
                                       "Where the runs run: local child processes or one Slurm "
                                       "job array (the sweep folder on a shared file system)")
                           ->check(CLI::IsMember({"local", "slurm"})));
  AddSlurmOptions(cmd, args.get());
  for (CLI::Option* o : args->slurm_only) args->grid.push_back(o);
  AddExternalArgs(cmd, &args->external);
  cmd->add_option("--collect", args->collect_dir,
                  "Only aggregate the sweep folder DIR (runs produced elsewhere, copied back)")
      ->type_name("DIR");
  cmd->callback([args] {
    if (args->collect_dir.empty()) {
      Sweep(*args);
    } else {
      Collect(*args);
    }
  });
}

}  // namespace app
