// The Slurm backend of glio sweep: the incomplete runs of a plan as one job array on a cluster.
// The sweep folder (and the glio executable, the scenario and the working directory) must be on a
// file system every node shares: the array tasks write their run folders there and glio, on the
// submitting host, watches them. Completion is judged by report.json exactly as for a local sweep,
// so a task killed by Slurm (time limit, preemption, node failure, scancel) is simply incomplete.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "harness/sweep.h"

namespace harness {

struct SlurmOptions {
  int cpus_per_task = 1;  // also each run's --threads
  int max_parallel = 0;   // the %P of --array (tasks at once); 0: no limit
  std::string time;       // --time, e.g. "00:10:00"; empty: the partition's
  std::string mem;        // --mem, e.g. "2G"; empty: the partition's
  std::string partition;  // empty: the cluster's default partition
  std::string account;
  std::string qos;
  std::vector<std::string> sbatch_args;  // passed through as #SBATCH lines, e.g. "--exclusive"
  int retries = 0;                       // resubmissions of tasks that failed (not cancelled)
  bool dry_run = false;                  // write the batch script, print the sbatch command
  double poll_s = 1.0;                   // seconds between two looks at squeue and the folders
};

// What the backend tells its caller while it works.
struct SlurmEvents {
  std::function<void(int done, int total, const std::string& extra)> progress;
  std::function<void(const std::string& line)> message;
};

// Exit 2 (glio::InputError) unless a file can be created in `dir`: the runs and glio both write
// there.
void CheckFolderWritable(const std::string& dir);

// The batch script of one submission: an array over `indices` (of plan.runs, as in
// manifest.tsv) whose task i runs line i of <sweep_dir>/manifest.tsv. `sweep_dir`, `glio_exe`
// and `workdir` are absolute.
std::string FormatBatchScript(const std::string& title,
                              const std::string& sweep_dir,
                              const std::string& glio_exe,
                              const std::string& workdir,
                              const SlurmOptions& slurm,
                              const std::vector<int>& indices);

// Array task states from squeue or sacct lines "JOBID_INDEX|STATE ..." (other lines skipped).
std::map<int, std::string> ParseTaskStates(const std::string& text);

// True for the final states worth a resubmission: every failure except a cancellation (a user's
// scancel means stop; the folder stays resumable).
bool RetryableState(const std::string& state);

// Submits the incomplete runs of `plan` as one job array, follows it to its end, resubmits
// failed tasks up to slurm.retries times. Throws glio::InputError (exit 2) naming the problem when
// Slurm is missing, the folder is not writable, sbatch rejects the job (unknown partition, bad
// --time), or a job of an earlier submission of this folder is still queued or running.
SweepOutcome RunSlurmSweep(const SweepPlan& plan,
                           const std::string& title,
                           const SweepOptions& options,
                           const SlurmOptions& slurm,
                           const SlurmEvents& events);

}  // namespace harness
