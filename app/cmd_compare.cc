// glio compare: run folders (or sweep points: sweep/runs/<name>) side by side in one folder.
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/cli_common.h"
#include "reports/compare.h"
#include "reports/tum_io.h"

namespace app {
namespace {

struct CompareArgs {
  std::vector<std::string> run_dirs;
  std::string out_dir;
};

void Compare(const CompareArgs& args) {
  namespace fs = std::filesystem;
  std::vector<reports::ComparedRun> runs;
  std::vector<std::string> links;
  for (const std::string& dir : args.run_dirs) {
    const fs::path report = fs::path(dir) / "report.json";
    if (!fs::exists(report)) {
      throw glio::InputError(
          fmt::format("glio compare: {} is missing: not a finished run folder", report.string()),
          2);
    }
    reports::ComparedRun r;
    r.label = dir;
    try {
      r.report = reports::ReadRunReport(report.string());
    } catch (const glio::InputError& e) {
      throw glio::InputError(fmt::format("glio compare: {}", e.what()), 2);
    }
    runs.push_back(std::move(r));
    links.push_back(
        fs::relative(fs::absolute(dir) / "index.html", fs::absolute(args.out_dir)).string());
  }
  PrepareOutputFolder(args.out_dir, "--out");
  try {
    reports::WriteCompare(runs, links, args.out_dir);
  } catch (const std::runtime_error& e) {
    throw glio::InputError(fmt::format("glio compare: {}", e.what()), 1);
  }
  std::printf("compared %zu runs: %s/index.html, compare.csv, compare.png\n", runs.size(),
              args.out_dir.c_str());
}

}  // namespace

void RegisterCompare(CLI::App& app) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* cmd = app.add_subcommand(
      "compare", "Put run folders (or sweep points) side by side: compare.csv, compare.png, HTML");
  cmd->add_option("run_dirs", args->run_dirs, "Run folders written by glio run (or sweep runs)")
      ->type_name("RUN_DIR...")
      ->required();
  cmd->add_option("--out", args->out_dir, "Folder to write")->type_name("DIR")->required();
  cmd->callback([args] { Compare(*args); });
}

}  // namespace app
