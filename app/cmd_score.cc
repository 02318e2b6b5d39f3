// glio score: adds estimates (TUM files, any frame) to an existing run folder, scores each with
// every metric of a built-in mode and redraws the folder's images and page.
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/cli_common.h"
#include "common/input_error.h"
#include "harness/score.h"
#include "metrics/mode_traits.h"
#include "reports/tum_io.h"

namespace app {
namespace {

struct ScoreArgs {
  std::string run_dir;
  std::vector<std::string> estimates;  // NAME=EST.tum
};

harness::ExtraEstimate ReadEstimate(const std::string& spec) {
  const std::size_t eq = spec.find('=');
  if (eq == std::string::npos) {
    throw glio::InputError(fmt::format("glio score: '{}': expected NAME=EST.tum", spec), 2);
  }
  harness::ExtraEstimate x;
  x.name = spec.substr(0, eq);
  if (!metrics::IsValidModeName(x.name)) {
    throw glio::InputError(
        fmt::format("glio score: '{}': the name must be 1-64 letters, digits, _ or "
                    "- (got '{}')",
                    spec, x.name),
        2);
  }
  const std::string path = spec.substr(eq + 1);
  try {
    x.trajectory = reports::ReadTum(path);
  } catch (const std::runtime_error& e) {
    throw glio::InputError(fmt::format("glio score: {}", e.what()), 2);
  }
  if (x.trajectory.empty())
    throw glio::InputError(fmt::format("glio score: {}: no poses", path), 2);
  return x;
}

void Score(const ScoreArgs& args) {
  namespace fs = std::filesystem;
  if (!fs::exists(fs::path(args.run_dir) / "report.json")) {
    throw glio::InputError(fmt::format("glio score: {}/report.json is missing: not a finished run "
                                       "folder",
                                       args.run_dir),
                           2);
  }
  std::vector<harness::ExtraEstimate> estimates;
  for (const std::string& spec : args.estimates) {
    estimates.push_back(ReadEstimate(spec));
    for (std::size_t i = 0; i + 1 < estimates.size(); ++i) {
      if (estimates[i].name == estimates.back().name) {
        throw glio::InputError(
            fmt::format("glio score: the name '{}' is given twice", estimates.back().name), 2);
      }
    }
  }
  std::vector<std::pair<std::string, std::string>> failed;
  try {
    failed = harness::AddEstimatesToRunFolder(args.run_dir, estimates);
  } catch (const glio::InputError& e) {
    throw glio::InputError(fmt::format("glio score: {}", e.what()), 2);
  }
  for (const auto& [name, reason] : failed)
    std::printf("FAILED %s: %s\n", name.c_str(), reason.c_str());
  std::printf("scored %zu estimate(s) into %s (report.json, errors.csv, images, index.html)\n",
              estimates.size() - failed.size(), args.run_dir.c_str());
  if (!failed.empty()) {
    throw glio::InputError(
        fmt::format("glio score: {} estimate(s) could not be scored", failed.size()), 1);
  }
}

}  // namespace

void RegisterScore(CLI::App& app) {
  auto args = std::make_shared<ScoreArgs>();
  CLI::App* cmd = app.add_subcommand(
      "score",
      "Add estimates (TUM, any frame: anchored at their first pose on the truth) to a run folder, "
      "score them with every metric of a built-in mode and redraw its report");
  cmd->add_option("run_dir", args->run_dir, "Run folder written by glio run")
      ->type_name("RUN_DIR")
      ->required();
  cmd->add_option("estimates", args->estimates, "Estimates to add, each NAME=EST.tum")
      ->type_name("NAME=EST.tum")
      ->required();
  cmd->callback([args] { Score(*args); });
}

}  // namespace app
