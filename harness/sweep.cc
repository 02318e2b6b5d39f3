// Sweeps run each combination as a child process (`glio run ... --threads 1`), so that runs
// are isolated (a crash costs one run), parallel without sharing the physics/LiDAR state, and
// the parent stays a small scheduler. Completion is judged only by report.json, which runs
// write via temp file + rename: a folder without it is redone from scratch.
#include "harness/sweep.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "common/input_error.h"

extern char** environ;

namespace harness {

namespace fs = std::filesystem;

namespace {

// The values of `--vary key=a,b,c`, empty ones kept (ParseVary reports them).
std::vector<std::string> SplitVaryValues(const std::string& text) {
  std::vector<std::string> out;
  std::string current;
  for (char c : text) {
    if (c == ',') {
      out.push_back(current);
      current.clear();
    } else {
      current.push_back(c);
    }
  }
  out.push_back(current);
  return out;
}

// A file-name-safe, collision-free rendering of "key=value": keeps [A-Za-z0-9._=-] and writes
// every other byte as %XX (so '%' itself too), so that "+5" and "-5" (or "a b" and "a-b") get
// different folders. Uniqueness of the whole plan is checked again in BuildSweepPlan.
std::string SafeName(const std::string& text) {
  std::string out;
  for (char c : text) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '-' || c == '=';
    if (ok) {
      out.push_back(c);
    } else {
      out += fmt::format("%{:02X}", static_cast<unsigned>(static_cast<unsigned char>(c)));
    }
  }
  return out;
}

// A folder name longer than this does not fit a file name (NAME_MAX on Linux file systems).
constexpr std::size_t kMaxFolderNameBytes = 255;

}  // namespace

SweepAxis ParseVary(const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw glio::InputError(fmt::format("--vary '{}': expected key=v1,v2,...", spec));
  }
  SweepAxis axis;
  axis.key = spec.substr(0, eq);
  axis.values = SplitVaryValues(spec.substr(eq + 1));
  std::set<std::string> seen;
  for (const std::string& v : axis.values) {
    if (v.empty()) {
      throw glio::InputError(fmt::format("--vary '{}': empty value in the list", spec));
    }
    if (!seen.insert(v).second) {
      throw glio::InputError(fmt::format("--vary '{}': value '{}' is listed twice", spec, v));
    }
  }
  return axis;
}

SweepPlan BuildSweepPlan(std::string scenario_path,
                         std::vector<std::string> base_sets,
                         std::vector<SweepAxis> axes,
                         int num_seeds,
                         std::uint64_t base_seed) {
  if (num_seeds < 1) throw glio::InputError(fmt::format("--seeds {}: expected >= 1", num_seeds));
  // Each run's --seed overrides the scenario's seed key: a varied seed would name its runs after
  // seed after seed and run the same one.
  for (const SweepAxis& a : axes) {
    if (a.key == "seed") {
      throw glio::InputError(
          "--vary seed: each run's seed comes from --seed (the first) and --seeds (how many)");
    }
  }
  std::set<std::string> keys;
  for (const SweepAxis& a : axes) {
    if (!keys.insert(a.key).second) {
      throw glio::InputError(fmt::format("--vary: key '{}' is varied twice", a.key));
    }
  }
  SweepPlan plan;
  plan.scenario_path = std::move(scenario_path);
  plan.base_sets = std::move(base_sets);
  plan.axes = std::move(axes);
  for (int s = 0; s < num_seeds; ++s) plan.seeds.push_back(base_seed + static_cast<unsigned>(s));

  // Odometer over the axes, first axis slowest; seeds innermost.
  std::vector<std::size_t> index(plan.axes.size(), 0);
  std::set<std::string> names;  // run folder names: each must be unique before any run starts
  while (true) {
    for (std::uint64_t seed : plan.seeds) {
      SweepRun run;
      run.seed = seed;
      std::string name;
      for (std::size_t a = 0; a < plan.axes.size(); ++a) {
        const std::string& value = plan.axes[a].values[index[a]];
        run.sets.emplace_back(plan.axes[a].key, value);
        name += SafeName(plan.axes[a].key + "=" + value) + "__";
      }
      run.name = name + fmt::format("seed-{}", seed);
      if (run.name.size() > kMaxFolderNameBytes) {
        throw glio::InputError(fmt::format(
            "--vary: the run folder name of one grid point is {} bytes long (at most {}): "
            "use shorter values",
            run.name.size(), kMaxFolderNameBytes));
      }
      if (!names.insert(run.name).second) {
        throw glio::InputError(fmt::format(
            "--vary: two grid points map to the same run folder '{}': change a value", run.name));
      }
      plan.runs.push_back(std::move(run));
    }
    std::size_t a = plan.axes.size();
    while (a > 0) {
      --a;
      if (++index[a] < plan.axes[a].values.size()) break;
      index[a] = 0;
      if (a == 0) return plan;
    }
    if (plan.axes.empty()) return plan;
  }
}

std::vector<std::string> RunArguments(const SweepPlan& plan,
                                      const SweepRun& run,
                                      const std::string& run_dir,
                                      int threads) {
  std::vector<std::string> args = {"run"};
  if (!plan.scenario_path.empty()) args.push_back(plan.scenario_path);
  for (const std::string& s : plan.base_sets) {
    args.push_back("--set");
    args.push_back(s);
  }
  for (const auto& [key, value] : run.sets) {
    args.push_back("--set");
    args.push_back(key + "=" + value);
  }
  args.insert(args.end(), {"--seed", std::to_string(run.seed), "--out", run_dir, "--threads",
                           std::to_string(threads), "--quiet"});
  args.insert(args.end(), plan.run_args.begin(), plan.run_args.end());
  return args;
}

bool RunIsComplete(const std::string& run_dir) {
  std::ifstream in(fs::path(run_dir) / "report.json");
  if (!in) return false;
  const nlohmann::json report = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  return report.is_object() && report.value("schema", "") == "glio.report/1" &&
         report.contains("runs");
}

double RunFractionDone(const std::string& run_dir) {
  std::ifstream in(fs::path(run_dir) / "progress.txt");
  double done = 0.0, total = 0.0;
  if (!(in >> done >> total) || !(total > 0.0)) return 0.0;
  return std::clamp(done / total, 0.0, 1.0);
}

namespace {

// Starts the glio child of one sweep run in its (fresh) folder; its output goes to the run's own
// log, keeping the sweep's terminal readable. Returns posix_spawn's result.
int SpawnRun(const SweepPlan& plan,
             const SweepOptions& options,
             const SweepRun& run,
             const fs::path& dir,
             pid_t* pid) {
  fs::remove_all(dir);  // a partial folder from a killed sweep is redone from scratch
  fs::create_directories(dir);
  std::vector<std::string> args = RunArguments(plan, run, dir.string());
  args.insert(args.begin(), options.glio_exe);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string log = (dir / "run.log").string();
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  const int rc =
      posix_spawn(pid, options.glio_exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc;
}

}  // namespace

SweepOutcome RunSweep(const SweepPlan& plan,
                      const SweepOptions& options,
                      const std::function<void(double, int)>& on_progress) {
  SweepOutcome outcome;
  outcome.total = static_cast<int>(plan.runs.size());
  const fs::path runs_root = fs::path(options.out_dir) / "runs";
  fs::create_directories(runs_root);

  std::vector<const SweepRun*> todo;
  for (const SweepRun& run : plan.runs) {
    if (RunIsComplete((runs_root / run.name).string())) {
      ++outcome.skipped;
    } else {
      todo.push_back(&run);
    }
  }
  int done = outcome.skipped;
  if (on_progress) on_progress(done, outcome.total);

  std::map<pid_t, const SweepRun*> running;
  std::size_t next = 0;
  const int jobs = std::max(1, options.jobs);
  while (next < todo.size() || !running.empty()) {
    // Start children up to the job limit.
    while (next < todo.size() && static_cast<int>(running.size()) < jobs) {
      const SweepRun* run = todo[next++];
      const fs::path dir = runs_root / run->name;
      pid_t pid = 0;
      const int rc = SpawnRun(plan, options, *run, dir, &pid);
      if (rc != 0) {
        ++outcome.failed;
        outcome.failed_runs.push_back(run->name);
        outcome.failed_reasons.push_back("not started");
        ++done;
        if (on_progress) on_progress(done, outcome.total);
        continue;
      }
      running[pid] = run;
    }
    if (running.empty()) break;
    // Wait for any child, showing the progress within the running ones meanwhile.
    int status = 0;
    pid_t pid = 0;
    while ((pid = waitpid(-1, &status, WNOHANG)) == 0) {
      if (on_progress) {
        double partial = 0.0;
        for (const auto& [p, r] : running)
          partial += RunFractionDone((runs_root / r->name).string());
        on_progress(done + partial, outcome.total);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    if (pid < 0) break;
    auto it = running.find(pid);
    if (it == running.end()) continue;
    const SweepRun* run = it->second;
    running.erase(it);
    ++outcome.ran;
    ++done;
    const bool exited = WIFEXITED(status);
    const int code = exited ? WEXITSTATUS(status) : -1;
    if (!exited || (code != 0 && code != 1) || !RunIsComplete((runs_root / run->name).string())) {
      ++outcome.failed;
      outcome.failed_runs.push_back(run->name);
      outcome.failed_reasons.push_back(
          exited ? fmt::format("exit {}", code)
                 : fmt::format("signal {}", WIFSIGNALED(status) ? WTERMSIG(status) : 0));
    }
    if (on_progress) on_progress(done, outcome.total);
  }
  return outcome;
}

}  // namespace harness
