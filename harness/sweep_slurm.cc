// One job array per submission, described entirely by files in the sweep folder (manifest.tsv,
// slurm/array.sh, slurm/jobs.txt), so that what runs on the nodes can be read and resubmitted by
// hand. Task states come from sacct when accounting is on and from squeue otherwise; they only
// explain a failure: whether a run is done is always decided by its report.json.
#include "harness/sweep_slurm.h"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <thread>

#include "common/input_error.h"
#include "harness/subprocess.h"
#include "harness/sweep_manifest.h"
#include "reports/tum_io.h"

namespace harness {

namespace fs = std::filesystem;

namespace {

// The first line of a command's complaint, for a one-line error.
std::string FirstLine(const CommandResult& r) {
  const std::string& text = r.err.empty() ? r.out : r.err;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty()) return glio::OneLine(line, 300);
  }
  return fmt::format("exit {}", r.exit_code);
}

// Exit 2 unless Slurm's client commands are on PATH.
void CheckSlurmCommands() {
  for (const char* exe : {"sbatch", "squeue"}) {
    if (FindOnPath(exe).empty()) {
      throw glio::InputError(fmt::format(
          "--backend slurm: '{}' is not on PATH (no Slurm on this machine? use --backend local)",
          exe));
    }
  }
}

// The last job id in slurm/jobs.txt, or "".
std::string LastJob(const fs::path& jobs_file) {
  std::ifstream in(jobs_file);
  std::string line;
  std::string last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

// Exit 2 when the previous submission of this folder still has tasks queued or running: a
// second array would run those runs twice.
void RefuseActiveJob(const fs::path& jobs_file) {
  const std::string job = LastJob(jobs_file);
  if (job.empty()) return;
  const CommandResult r = RunCommand({"squeue", "-h", "-r", "-j", job, "-o", "%i"});
  if (r.exit_code == 0 && r.out.find_first_not_of(" \n") != std::string::npos) {
    throw glio::InputError(
        fmt::format("--backend slurm: Slurm job {} of this sweep folder is still queued or running "
                    "(wait for it, or scancel {})",
                    job, job));
  }
}

// The #SBATCH lines of the options the user gave.
std::string SbatchLines(const SlurmOptions& slurm) {
  std::string s = fmt::format("#SBATCH --cpus-per-task={}\n", slurm.cpus_per_task);
  const std::pair<const char*, const std::string*> optional[] = {{"time", &slurm.time},
                                                                 {"mem", &slurm.mem},
                                                                 {"partition", &slurm.partition},
                                                                 {"account", &slurm.account},
                                                                 {"qos", &slurm.qos}};
  for (const auto& [flag, value] : optional) {
    if (!value->empty()) s += fmt::format("#SBATCH --{}={}\n", flag, *value);
  }
  for (const std::string& extra : slurm.sbatch_args) s += "#SBATCH " + extra + "\n";
  return s;
}

// sbatch --test-only, then the real submission; returns the job id.
std::string Submit(const std::string& script, bool check_first) {
  if (check_first) {
    const CommandResult test = RunCommand({"sbatch", "--test-only", script});
    if (test.exit_code != 0) {
      throw glio::InputError(
          fmt::format("--backend slurm: sbatch rejects the job: {}", FirstLine(test)));
    }
  }
  const CommandResult r = RunCommand({"sbatch", "--parsable", script});
  const std::string job = r.out.substr(0, r.out.find_first_of(";\n"));
  if (r.exit_code != 0 || job.empty() || job.find_first_not_of("0123456789") != std::string::npos) {
    throw glio::InputError(fmt::format("--backend slurm: sbatch failed: {}", FirstLine(r)), 1);
  }
  return job;
}

// Counts the runs with a complete report.json (a complete run stays complete: not re-read).
int CountComplete(const SweepPlan& plan, const fs::path& runs_root, std::vector<bool>* complete) {
  int n = 0;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    if (!(*complete)[i]) (*complete)[i] = RunIsComplete((runs_root / plan.runs[i].name).string());
    n += (*complete)[i] ? 1 : 0;
  }
  return n;
}

// Polls squeue until no task of `job` is queued or running, reporting progress.
void WaitForJob(const std::string& job,
                const SweepPlan& plan,
                const fs::path& runs_root,
                const SlurmOptions& slurm,
                const SlurmEvents& events,
                std::vector<bool>* complete) {
  int failures = 0;
  while (true) {
    const CommandResult r = RunCommand({"squeue", "-h", "-r", "-j", job, "-o", "%i|%T"});
    const int done = CountComplete(plan, runs_root, complete);
    if (r.exit_code != 0) {
      // A purged job is "Invalid job id"; anything else may be a passing controller hiccup.
      if (r.err.find("Invalid job id") != std::string::npos) return;
      if (++failures >= 30) {
        throw glio::InputError(
            fmt::format("squeue keeps failing ({}); job {} may still run: rerun the "
                        "sweep later to resume",
                        FirstLine(r), job),
            1);
      }
    } else {
      failures = 0;
      int running = 0;
      int pending = 0;
      for (const auto& [index, state] : ParseTaskStates(r.out)) {
        running += state == "RUNNING" ? 1 : 0;
        pending += state == "PENDING" ? 1 : 0;
      }
      if (r.out.find_first_not_of(" \n") == std::string::npos) return;
      if (events.progress) {
        events.progress(done, static_cast<int>(plan.runs.size()),
                        fmt::format("job {}: {} running, {} pending", job, running, pending));
      }
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(slurm.poll_s));
  }
}

// The final state of each task of `job`: sacct when accounting is on, squeue's memory otherwise.
std::map<int, std::string> FinalStates(const std::string& job) {
  const CommandResult acct =
      RunCommand({"sacct", "-n", "-X", "-P", "-j", job, "-o", "JobID,State"});
  if (acct.exit_code == 0) {
    std::map<int, std::string> states = ParseTaskStates(acct.out);
    if (!states.empty()) return states;
  }
  return ParseTaskStates(
      RunCommand({"squeue", "-h", "-r", "-t", "all", "-j", job, "-o", "%i|%T"}).out);
}

// One sweep's submissions: the paths, the options, what is complete, each failed task's state.
struct SlurmSweep {
  const SweepPlan& plan;
  const std::string& title;
  const SweepOptions& options;
  const SlurmOptions& slurm;
  const SlurmEvents& events;
  fs::path sweep_dir;
  fs::path runs_root;
  fs::path slurm_dir;
  std::vector<bool> complete;
  std::map<int, std::string> last_state;  // of the tasks that ended without a complete run
};

void Say(const SlurmEvents& events, const std::string& line) {
  if (events.message) events.message(line);
}

std::string ScriptPath(const SlurmSweep& sweep) { return (sweep.slurm_dir / "array.sh").string(); }

void WriteScript(const SlurmSweep& sweep, const std::vector<int>& indices) {
  reports::WriteFileAtomic(
      ScriptPath(sweep),
      FormatBatchScript(sweep.title, sweep.sweep_dir.string(), sweep.options.glio_exe,
                        fs::current_path().string(), sweep.slurm, indices));
}

// Submits `todo` as one array, waits for it, returns the tasks to resubmit.
std::vector<int> RunAttempt(SlurmSweep* sweep, const std::vector<int>& todo, int attempt) {
  WriteScript(*sweep, todo);
  const std::string job = Submit(ScriptPath(*sweep), attempt == 0);
  std::ofstream(sweep->slurm_dir / "jobs.txt", std::ios::app) << job << "\n";
  Say(sweep->events,
      fmt::format(
          "submitted Slurm job {}: {} task(s){}", job, todo.size(),
          attempt > 0 ? fmt::format(" (retry {} of {})", attempt, sweep->slurm.retries) : ""));
  WaitForJob(job, sweep->plan, sweep->runs_root, sweep->slurm, sweep->events, &sweep->complete);
  CountComplete(sweep->plan, sweep->runs_root, &sweep->complete);
  const std::map<int, std::string> states = FinalStates(job);
  std::vector<int> retry;
  for (int index : todo) {
    const std::size_t i = static_cast<std::size_t>(index);
    if (sweep->complete[i]) continue;
    const auto it = states.find(index);
    const std::string state = it == states.end() ? "UNKNOWN" : it->second;
    sweep->last_state[index] = state;
    if (RetryableState(state)) retry.push_back(index);
    Say(sweep->events, fmt::format("task {} ({}): {}, no complete report.json", index,
                                   sweep->plan.runs[i].name, state));
  }
  return retry;
}

}  // namespace

void CheckFolderWritable(const std::string& dir) {
  const fs::path probe = fs::path(dir) / fmt::format(".glio-write-test-{}", getpid());
  std::FILE* f = std::fopen(probe.c_str(), "w");
  if (f == nullptr || std::fclose(f) != 0) {
    const std::string why = std::error_code(errno, std::generic_category()).message();
    throw glio::InputError(fmt::format("sweep folder {}: not writable ({})", dir, why));
  }
  std::error_code ec;
  fs::remove(probe, ec);
}

std::string FormatBatchScript(const std::string& title,
                              const std::string& sweep_dir,
                              const std::string& glio_exe,
                              const std::string& workdir,
                              const SlurmOptions& slurm,
                              const std::vector<int>& indices) {
  std::string array = FormatArrayIndices(indices);
  if (slurm.max_parallel > 0) array += fmt::format("%{}", slurm.max_parallel);
  std::string s = "#!/bin/bash\n";
  s +=
      fmt::format("# glio sweep {}: array task i runs line i of manifest.tsv (glio run).\n", title);
  s += fmt::format("#SBATCH --job-name=glio-sweep-{}\n", title);
  s += fmt::format("#SBATCH --array={}\n", array);
  s += SbatchLines(slurm);
  s += fmt::format("#SBATCH --output={}/slurm/logs/%A_%a.out\n", sweep_dir);
  s += fmt::format("#SBATCH --chdir={}\n", workdir);
  s += "set -euo pipefail\n";
  s += fmt::format("sweep={}\nglio={}\n", ShellQuote(sweep_dir), ShellQuote(glio_exe));
  s += R"(line=$(awk -F '\t' -v i="$SLURM_ARRAY_TASK_ID" '$1 == i' "$sweep/manifest.tsv")
[ -n "$line" ] || { echo "no run $SLURM_ARRAY_TASK_ID in $sweep/manifest.tsv" >&2; exit 2; }
mapfile -t -d $'\t' fields < <(printf '%s' "$line")
run_dir="$sweep/${fields[1]}"
# A partial folder of a killed task is redone from scratch, as in a local sweep.
rm -rf "$run_dir"
mkdir -p "$run_dir"
exec "$glio" "${fields[@]:2}" >"$run_dir/run.log" 2>&1
)";
  return s;
}

std::map<int, std::string> ParseTaskStates(const std::string& text) {
  std::map<int, std::string> states;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t underscore = line.find('_');
    const std::size_t bar = line.find('|');
    if (underscore == std::string::npos || bar == std::string::npos || bar < underscore) continue;
    const std::string index = line.substr(underscore + 1, bar - underscore - 1);
    if (index.empty() || index.size() > 9 ||
        index.find_first_not_of("0123456789") != std::string::npos) {
      continue;  // a pending range "123_[4-7%2]" or a step line
    }
    std::string state = line.substr(bar + 1);
    state = state.substr(0, state.find_first_of(" |\r"));
    states[std::stoi(index)] = state;
  }
  return states;
}

bool RetryableState(const std::string& state) { return state != "CANCELLED"; }

SweepOutcome RunSlurmSweep(const SweepPlan& plan,
                           const std::string& title,
                           const SweepOptions& options,
                           const SlurmOptions& slurm,
                           const SlurmEvents& events) {
  SlurmSweep sweep{plan, title, options, slurm, events, {}, {}, {}, {}, {}};
  sweep.sweep_dir = fs::absolute(options.out_dir).lexically_normal();
  sweep.runs_root = sweep.sweep_dir / "runs";
  sweep.slurm_dir = sweep.sweep_dir / "slurm";
  if (!slurm.dry_run) CheckSlurmCommands();
  CheckFolderWritable(sweep.sweep_dir.string());
  fs::create_directories(sweep.runs_root);
  fs::create_directories(sweep.slurm_dir / "logs");
  if (!slurm.dry_run) RefuseActiveJob(sweep.slurm_dir / "jobs.txt");

  SweepOutcome outcome;
  outcome.total = static_cast<int>(plan.runs.size());
  sweep.complete.assign(plan.runs.size(), false);
  outcome.skipped = CountComplete(plan, sweep.runs_root, &sweep.complete);
  std::vector<int> todo;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    if (!sweep.complete[i]) todo.push_back(static_cast<int>(i));
  }
  outcome.ran = static_cast<int>(todo.size());
  reports::WriteFileAtomic((sweep.sweep_dir / "manifest.tsv").string(),
                           FormatManifest(plan, sweep.runs_root.string(), slurm.cpus_per_task));
  if (slurm.dry_run) {
    WriteScript(sweep, todo);
    Say(events, todo.empty() ? std::string("dry run: every run is complete; nothing to submit")
                             : fmt::format("dry run: {} task(s); submit with: sbatch --parsable {}",
                                           todo.size(), ShellQuote(ScriptPath(sweep))));
    outcome.ran = 0;
    return outcome;
  }
  for (int attempt = 0; attempt <= slurm.retries && !todo.empty(); ++attempt) {
    todo = RunAttempt(&sweep, todo, attempt);
  }
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    const auto it = sweep.last_state.find(static_cast<int>(i));
    if (sweep.complete[i] || it == sweep.last_state.end()) continue;
    ++outcome.failed;
    outcome.failed_runs.push_back(plan.runs[i].name);
    outcome.failed_reasons.push_back(it->second);
  }
  return outcome;
}

}  // namespace harness
