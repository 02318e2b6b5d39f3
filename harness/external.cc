// External estimators: record, run with a time limit, read back, score.
#include "harness/external.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "common/input_error.h"
#include "common/seconds_since.h"
#include "harness/dataset_record.h"
#include "harness/subprocess.h"
#include "metrics/mode_traits.h"
#include "reports/tum_io.h"

namespace harness {

namespace fs = std::filesystem;

namespace {

std::string Replace(std::string text, const std::string& key, const std::string& value) {
  for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at)) {
    text.replace(at, key.size(), value);
    at += value.size();
  }
  return text;
}

void RecordDataset(const Scenario& scenario, const std::string& path, const std::string& format) {
  datasets::WriteOptions options;
  if (!datasets::ParseDatasetFormat(format, &options.format)) {
    throw glio::InputError("--external-format: expected kitti or bag, got '" + format + "'");
  }
  const datasets::DatasetMetadata metadata =
      RecordMetadata(scenario, datasets::CloudLayout::kVelodyne);
  datasets::DatasetWriter writer(path, metadata, options);
  RecordScenario(scenario, &writer, {});
}

void WriteResult(const std::string& path, const ExternalEstimator& e, const ExternalResult& r) {
  nlohmann::ordered_json j;
  j["name"] = e.name;
  j["command"] = e.command;
  j["exit_code"] = r.exit_code;
  j["timed_out"] = r.timed_out;
  j["wall_s"] = r.wall_s;
  j["failure"] = r.failure;
  reports::WriteFileAtomic(path, j.dump(2) + "\n");
}

// Runs one estimator; the failure reason is empty when its TUM was read.
ExternalResult RunOne(const ExternalEstimator& e,
                      const std::string& dataset,
                      const std::string& dir,
                      const ExternalOptions& options,
                      ExtraEstimate* estimate) {
  ExternalResult r;
  r.name = e.name;
  fs::create_directories(dir);
  const std::string out = (fs::path(dir) / "est.tum").string();
  fs::remove(out);
  const std::string command =
      Replace(Replace(e.command, "{dataset}", ShellQuote(dataset)), "{out}", ShellQuote(out));
  const auto t0 = std::chrono::steady_clock::now();
  r.exit_code = RunShellWithLimit(command, (fs::path(dir) / "output.log").string(),
                                  options.time_limit_s, &r.timed_out);
  r.wall_s = glio::SecondsSince(t0);
  estimate->name = e.name;
  if (r.timed_out) {
    r.failure = fmt::format("killed after its time limit of {:g} s", options.time_limit_s);
  } else if (r.exit_code != 0) {
    r.failure = "exited with code " + std::to_string(r.exit_code) + " (see external/" + e.name +
                "/output.log)";
  } else if (!fs::exists(out)) {
    r.failure = "exited 0 but wrote no " + out;
  } else {
    try {
      estimate->trajectory = reports::ReadTum(out);
    } catch (const std::runtime_error& error) {
      r.failure = std::string("wrote an invalid TUM file: ") + error.what();
    }
  }
  if (!r.failure.empty()) estimate->failure = r.failure;
  return r;
}

}  // namespace

ExternalEstimator ParseExternal(const std::string& spec) {
  const std::size_t eq = spec.find('=');
  ExternalEstimator e;
  if (eq == std::string::npos || eq == 0) {
    throw glio::InputError("--external " + spec + ": expected NAME='CMD {dataset} {out}'");
  }
  e.name = spec.substr(0, eq);
  e.command = spec.substr(eq + 1);
  if (!metrics::IsValidModeName(e.name)) {
    throw glio::InputError("--external " + spec +
                           ": the name must be 1-64 letters, digits, _ or -");
  }
  if (e.command.find("{out}") == std::string::npos) {
    throw glio::InputError("--external " + spec +
                           ": the command must name {out}, where it writes its TUM estimate");
  }
  return e;
}

int RunShellWithLimit(const std::string& command,
                      const std::string& log_path,
                      double time_limit_s,
                      bool* timed_out) {
  *timed_out = false;
  const pid_t pid = fork();
  if (pid < 0) return 127;
  if (pid == 0) {
    // Child: its own process group (so the whole pipeline can be killed), output to the log.
    setpgid(0, 0);
    const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  setpgid(pid, pid);
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(time_limit_s);
  int status = 0;
  while (true) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (std::chrono::steady_clock::now() >= deadline) {
      *timed_out = true;
      kill(-pid, SIGKILL);
      waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
}

std::vector<ExternalResult> RunExternalEstimators(const Scenario& scenario,
                                                  const std::string& run_dir,
                                                  const std::vector<ExternalEstimator>& estimators,
                                                  const ExternalOptions& options) {
  std::vector<ExternalResult> results;
  if (estimators.empty()) return results;
  const fs::path root = fs::path(run_dir) / "external";
  fs::create_directories(root);
  const std::string dataset =
      (root / (options.dataset_format == "bag" ? "dataset.bag" : "dataset")).string();
  RecordDataset(scenario, dataset, options.dataset_format);
  std::vector<ExtraEstimate> estimates;
  for (const ExternalEstimator& e : estimators) {
    ExtraEstimate x;
    const std::string dir = (root / e.name).string();
    results.push_back(RunOne(e, dataset, dir, options, &x));
    WriteResult((fs::path(dir) / "result.json").string(), e, results.back());
    estimates.push_back(std::move(x));
  }
  // Estimates that cannot be scored (no pose near the truth in time) fail here.
  const auto failed = AddEstimatesToRunFolder(run_dir, estimates);
  for (const auto& [name, reason] : failed) {
    for (ExternalResult& r : results) {
      if (r.name == name && r.failure.empty()) r.failure = reason;
    }
  }
  return results;
}

}  // namespace harness
