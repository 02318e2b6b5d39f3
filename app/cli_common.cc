// Scenario options shared by the glio subcommands.
#include "app/cli_common.h"

#include <unistd.h>

#include <climits>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <system_error>

#include "harness/scenario_loader.h"

namespace app {

void AddExternalArgs(CLI::App* cmd, ExternalArgs* args) {
  cmd->add_option("--external", args->specs,
                  "An external estimator NAME='CMD {dataset} {out}' run on the recorded sensor "
                  "data; it writes a TUM estimate at {out}, scored beside the built-in modes "
                  "(repeatable)")
      ->type_name("NAME=CMD");
  cmd->add_option("--external-format", args->format,
                  "Dataset the external estimators read: kitti (folder, default) or bag")
      ->check(CLI::IsMember({"kitti", "bag"}));
  cmd->add_option("--external-time-limit", args->time_limit_s,
                  "Seconds an external estimator may run before it is killed (default 600)")
      ->check(CLI::Range(0.1, 1e6));
}

void AddScenarioArgs(CLI::App* cmd, ScenarioArgs* args, bool path_required) {
  CLI::Option* path =
      cmd->add_option("scenario", args->path,
                      path_required ? "Scenario file (scenarios/*.yaml)"
                                    : "Scenario file (scenarios/*.yaml); default: the "
                                      "embedded scenarios/quick.yaml");
  path->type_name("SCENARIO.yaml");
  if (path_required) path->required();
  cmd->add_option("--set", args->sets,
                  "Override one scenario key, e.g. --set world.rows=4 or "
                  "--set gnss.outages.0.duration_s=60 (repeatable; a list index equal to the "
                  "list's size appends an element)")
      ->type_name("KEY=VALUE")
      ->expected(1)
      ->take_all();
  cmd->add_option("--seed", args->seed_text, "Override the scenario's seed (unsigned integer)")
      ->type_name("N");
}

harness::Scenario LoadScenarioArgs(const ScenarioArgs& args) {
  std::optional<std::uint64_t> seed;
  if (!args.seed_text.empty()) seed = harness::ParseSeedOption(args.seed_text);
  return harness::LoadScenario(args.path, args.sets, seed);
}

void PrepareOutputFolder(const std::string& dir, const std::string& option) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw glio::InputError(option + " " + dir + ": exists and is not a folder", 2);
  }
  fs::create_directories(dir, ec);
  if (ec)
    throw glio::InputError(option + " " + dir + ": cannot create the folder (" + ec.message() + ")",
                           2);
}

std::string SelfExecutable(const std::string& command) {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) {
    throw glio::InputError(command + ": cannot find the glio executable (/proc/self/exe)", 1);
  }
  buf[n] = '\0';
  return buf;
}

}  // namespace app
