// glio realism: the simulation's statistics beside their published figures (realism.json,
// realism.md, realism.png), and with --ablate the effect ablation sweep (ablation.csv/.md/.png).
#include <unistd.h>

#include <climits>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "app/cli_common.h"
#include "common/input_error.h"
#include "harness/progress.h"
#include "harness/realism.h"
#include "harness/realism_ablation.h"
#include "harness/scenario_loader.h"

namespace app {
namespace {

struct RealismArgs {
  ScenarioArgs scenario;
  std::string out_dir;
  double duration_s = 30.0;
  bool ablate = false;
  int seeds = 1;
  int jobs = 0;
};

void Ablate(const RealismArgs& args, const harness::Scenario& base, const std::string& out) {
  const harness::SweepPlan plan =
      harness::BuildAblationPlan(args.scenario.path, args.scenario.sets, args.seeds, base.seed);
  for (const harness::SweepRun& run : plan.runs) {  // every variant is valid before any runs
    std::vector<std::string> sets = plan.base_sets;
    for (const auto& [key, value] : run.sets) sets.push_back(key + "=" + value);
    harness::LoadScenario(plan.scenario_path, sets, run.seed);
  }
  harness::SweepOptions options;
  options.out_dir = out;
  options.glio_exe = SelfExecutable("glio realism");
  const unsigned cores = std::thread::hardware_concurrency();
  options.jobs = args.jobs > 0 ? args.jobs : static_cast<int>(cores > 0 ? cores : 1);
  std::printf("ablation %s: %zu runs (%zu variants x %d seeds), %d in parallel -> %s\n",
              base.name.c_str(), plan.runs.size(), plan.runs.size() / plan.seeds.size(), args.seeds,
              options.jobs, out.c_str());
  harness::Progress progress("ablation " + base.name, static_cast<double>(plan.runs.size()),
                             "runs");
  const harness::SweepOutcome outcome =
      harness::RunSweep(plan, options, [&](double done, int) { progress.Update(done); });
  progress.Finish();
  const std::vector<harness::AblationRow> rows = harness::WriteAblationReport(plan, out, base.name);
  for (const harness::AblationRow& r : rows) {
    std::printf("  %-18s %-5s ATE %.3f m (worst %.3f)  rot %.2f deg  row switches %.1f\n",
                r.variant.c_str(), r.mode.c_str(), r.ate_trans_rmse_m, r.ate_trans_rmse_max_m,
                r.ate_rot_rmse_deg, r.row_switches);
  }
  std::printf("wrote %s/ablation.md, ablation.csv, ablation.png\n", out.c_str());
  if (outcome.failed > 0) {
    throw glio::InputError(
        "glio realism: " + std::to_string(outcome.failed) + " ablation run(s) failed", 1);
  }
}

void Realism(const RealismArgs& args) {
  const harness::Scenario scenario = LoadScenarioArgs(args.scenario);
  const std::string out = args.out_dir.empty() ? "realism/" + scenario.name : args.out_dir;
  if (args.ablate) {
    Ablate(args, scenario, out);
    return;
  }
  harness::RealismOptions options;
  options.duration_s = args.duration_s;
  std::printf("realism %s: simulating %.0f s (seed %llu) ...\n", scenario.name.c_str(),
              std::min(options.duration_s, scenario.duration_s),
              static_cast<unsigned long long>(scenario.seed));
  std::fflush(stdout);
  const harness::RealismReport report = harness::MeasureRealism(scenario, options);
  harness::WriteRealismReport(report, out);
  for (const harness::RealismStat& s : report.stats) {
    std::printf("  %-9s %-62s %s\n", s.group.c_str(), s.name.c_str(),
                s.measured ? (std::to_string(s.simulated) + " " + s.unit).c_str() : "off");
  }
  std::printf("wrote %s/realism.md, realism.json, realism.png\n", out.c_str());
}

}  // namespace

void RegisterRealism(CLI::App& app) {
  auto args = std::make_shared<RealismArgs>();
  CLI::App* cmd = app.add_subcommand(
      "realism",
      "The simulation's statistics beside their published figures; --ablate: effect ablation");
  AddScenarioArgs(cmd, &args->scenario, /*path_required=*/false);
  cmd->add_option("--out", args->out_dir, "Output folder (default: realism/<scenario name>)")
      ->type_name("DIR");
  cmd->add_option("--duration", args->duration_s,
                  "Simulated seconds measured (capped at the scenario's duration_s)")
      ->check(CLI::Range(5.0, 3600.0));
  cmd->add_flag("--ablate", args->ablate,
                "Run the scenario with all effects on, each off alone and all off (a sweep)");
  cmd->add_option("--seeds", args->seeds, "Seeds per ablation variant")->check(CLI::Range(1, 1000));
  cmd->add_option("-j,--jobs", args->jobs, "Ablation runs in parallel (default: the cores)")
      ->check(CLI::Range(1, 256));
  cmd->callback([args] { Realism(*args); });
}

}  // namespace app
