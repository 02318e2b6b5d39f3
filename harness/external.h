// External estimators (`glio run --external NAME='CMD {dataset} {out}'`): the run's sensor data
// is recorded as a dataset (KITTI-style folder or ROS1 bag), each command runs on it through
// /bin/sh with a time limit, and the TUM it writes at {out} is scored beside the built-in modes.
// A command that fails, hangs or writes no valid TUM is a failed mode with its reason.
#pragma once

#include <string>
#include <vector>

#include "harness/scenario.h"
#include "harness/score.h"

namespace harness {

struct ExternalEstimator {
  std::string name;
  std::string command;  // {dataset} and {out} are replaced by shell-quoted paths
};

// Parses NAME=CMD; throws glio::InputError (exit 2) naming the option on a bad name or an empty
// command, or a command that names neither {dataset} nor {out}.
ExternalEstimator ParseExternal(const std::string& spec);

struct ExternalOptions {
  std::string dataset_format = "kitti";  // kitti | bag
  double time_limit_s = 600.0;
};

// What happened to one command, written to <run>/external/<name>/result.json too.
struct ExternalResult {
  std::string name;
  int exit_code = -1;  // 128 + N: killed by signal N
  bool timed_out = false;
  double wall_s = 0.0;
  std::string failure;  // empty: est.tum read and scored
};

// Runs the command with /bin/sh -c in its own process group, stdout and stderr to `log_path`;
// kills the group after time_limit_s. Returns the exit code (128 + signal), timed_out set.
int RunShellWithLimit(const std::string& command,
                      const std::string& log_path,
                      double time_limit_s,
                      bool* timed_out);

// Records the scenario into <run_dir>/external/dataset (once), runs every command and adds
// their estimates to the run folder (AddEstimatesToRunFolder).
std::vector<ExternalResult> RunExternalEstimators(const Scenario& scenario,
                                                  const std::string& run_dir,
                                                  const std::vector<ExternalEstimator>& estimators,
                                                  const ExternalOptions& options);

}  // namespace harness
