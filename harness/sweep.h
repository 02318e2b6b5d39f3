// Parameter sweeps: the cartesian product of --vary axes x seeds, each run a child `glio run`
// process writing its own run folder. Resumable: a run whose report.json is complete (written
// atomically by the run) is never run again; a killed sweep restarted does each missing run once.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace harness {

// One --vary key=v1,v2,... axis.
struct SweepAxis {
  std::string key;
  std::vector<std::string> values;
};

struct SweepRun {
  std::string name;                                       // folder name under <out>/runs/
  std::vector<std::pair<std::string, std::string>> sets;  // key, value of each axis
  std::uint64_t seed = 1;
};

struct SweepPlan {
  std::string scenario_path;           // empty: the embedded default scenario
  std::vector<std::string> base_sets;  // --set given to the sweep itself, applied first
  std::vector<SweepAxis> axes;
  std::vector<std::uint64_t> seeds;
  std::vector<SweepRun> runs;         // axes product (first axis slowest) x seeds
  std::vector<std::string> run_args;  // more `glio run` arguments of every run (--external ...)
};

// Parses "key=v1,v2,..." (throws glio::InputError naming the --vary spec).
SweepAxis ParseVary(const std::string& spec);

// The runs of the product of `axes` and seeds base_seed, base_seed + 1, ... (num_seeds of them).
SweepPlan BuildSweepPlan(std::string scenario_path,
                         std::vector<std::string> base_sets,
                         std::vector<SweepAxis> axes,
                         int num_seeds,
                         std::uint64_t base_seed);

// The command-line arguments of `glio run` (without the program) for one run of the plan, with
// `threads` worker threads.
std::vector<std::string> RunArguments(const SweepPlan& plan,
                                      const SweepRun& run,
                                      const std::string& run_dir,
                                      int threads = 1);

// True when run_dir/report.json exists, parses and carries the glio.report/1 schema.
bool RunIsComplete(const std::string& run_dir);

struct SweepOptions {
  std::string out_dir;
  std::string glio_exe;  // path of the glio executable the children run
  int jobs = 2;          // parallel child processes
};

struct SweepOutcome {
  int total = 0;
  int skipped = 0;  // already complete before this call
  int ran = 0;
  int failed = 0;  // child exited with 2 or crashed (exit 1 = thresholds missed: counted
                   // as a complete run)
  std::vector<std::string> failed_runs;
  std::vector<std::string> failed_reasons;  // parallel to failed_runs: "exit 2", "TIMEOUT", ...
};

// Runs every incomplete run of the plan with up to `jobs` children at a time; `on_progress`
// is called about every 0.2 s with the runs done so far, counting each running child by the
// share of its simulated time done (its progress.txt), and the total.
SweepOutcome RunSweep(const SweepPlan& plan,
                      const SweepOptions& options,
                      const std::function<void(double done, int total)>& on_progress);

// The share in [0, 1] of a running child's simulated time done, from its progress.txt; 0 when
// there is none yet or it cannot be read.
double RunFractionDone(const std::string& run_dir);

}  // namespace harness
