// Shared pieces of the glio subcommands: the exit-code error, the scenario options every
// scenario-taking command offers (SCENARIO, --set, --seed) and the scenario loading helper.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/input_error.h"
#include "harness/scenario.h"

namespace app {

// What a user wrote for the scenario on the command line.
struct ScenarioArgs {
  std::string path;               // empty: the embedded default (scenarios/quick.yaml)
  std::vector<std::string> sets;  // repeated --set key.path=value, applied in order
  std::string seed_text;          // --seed N (validated when loading), empty if absent
};

// Adds the SCENARIO positional (required or optional) and the --set/--seed options to `cmd`.
void AddScenarioArgs(CLI::App* cmd, ScenarioArgs* args, bool path_required);

// The --external options of glio run and glio sweep.
struct ExternalArgs {
  std::vector<std::string> specs;  // NAME=CMD
  std::string format = "kitti";
  double time_limit_s = 600.0;
};

// Adds --external (repeatable), --external-format and --external-time-limit to `cmd`.
void AddExternalArgs(CLI::App* cmd, ExternalArgs* args);

// Loads, overrides and validates the scenario; throws glio::InputError (exit 2) on bad input.
harness::Scenario LoadScenarioArgs(const ScenarioArgs& args);

// Creates the output folder `dir` given by `option` (e.g. "--out"); exit 2 with one line when it
// names an existing file or cannot be created.
void PrepareOutputFolder(const std::string& dir, const std::string& option);

// Path of the running glio executable (/proc/self/exe), for the children of sweeps; throws
// glio::InputError (exit 1) naming `command` if it cannot be read.
std::string SelfExecutable(const std::string& command);

// One registration function per subcommand (one file each: cmd_<name>.cc).
void RegisterRun(CLI::App& app);
void RegisterSweep(CLI::App& app);
void RegisterEval(CLI::App& app);
void RegisterRecord(CLI::App& app);
void RegisterReplay(CLI::App& app);
void RegisterWorld(CLI::App& app);
void RegisterRender(CLI::App& app);
void RegisterScore(CLI::App& app);
void RegisterCompare(CLI::App& app);
void RegisterRealism(CLI::App& app);

}  // namespace app
