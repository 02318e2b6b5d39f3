// glio render: (re)draw the images and the page of a run folder from its files (report.json,
// gt.tum, est*.tum, gnss_fixes.csv, errors.csv, scenario.yaml), e.g. after changing the plots.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "app/cli_common.h"
#include "harness/run_images.h"
#include "harness/scenario_loader.h"
#include "reports/run_folder.h"
#include "reports/tum_io.h"
#include "worlds/generate.h"

namespace app {
namespace {

struct RenderArgs {
  std::string run_dir;
  bool scene = false;
};

void Render(const RenderArgs& args) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(args.run_dir)) {
    throw glio::InputError(
        "glio render: '" + args.run_dir + "' is not a run folder (no such directory)", 2);
  }
  if (!fs::exists(fs::path(args.run_dir) / "report.json")) {
    throw glio::InputError(
        "glio render: " + args.run_dir + "/report.json is missing: not a finished run folder", 2);
  }
  reports::RunFolder folder;
  try {
    folder = reports::ReadRunFolder(args.run_dir);
  } catch (const glio::InputError& e) {
    throw glio::InputError(std::string("glio render: ") + e.what(), 2);
  }
  // The orchard underlay comes from the run's own scenario (the world is regenerated from it).
  std::unique_ptr<worlds::World> world;
  std::unique_ptr<harness::Scenario> scenario;
  if (!folder.scenario_yaml.empty()) {
    const std::string source = (fs::path(args.run_dir) / "scenario.yaml").string();
    scenario = std::make_unique<harness::Scenario>(
        harness::LoadScenarioText(folder.scenario_yaml, source, "run", {}, std::nullopt));
    world = std::make_unique<worlds::World>(
        worlds::GenerateWorld(scenario->world, scenario->route, scenario->seed));
  }
  reports::RenderRunFolder(args.run_dir, world.get());
  if (args.scene) {
    if (!scenario)
      throw glio::InputError("glio render --scene: the run folder has no scenario.yaml", 2);
    harness::WriteScenePng(*scenario, *world, folder.truth, folder.estimates,
                           (fs::path(args.run_dir) / "scene.png").string());
  }
  // rpe.png is drawn only when a mode has RPE segments (a run long enough for them).
  const bool rpe = fs::exists(fs::path(args.run_dir) / "rpe.png");
  std::printf(
      "redrew %s/trajectory.png, errors.png, error_map.png, poses.png, track.png%s%s and "
      "index.html\n",
      args.run_dir.c_str(), rpe ? ", rpe.png" : "", args.scene ? ", scene.png" : "");
}

}  // namespace

void RegisterRender(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "(Re)draw the images of a run folder");
  cmd->add_option("run_dir", args->run_dir, "Run folder written by glio run")
      ->type_name("RUN_DIR")
      ->required();
  cmd->add_flag("--scene", args->scene, "Also re-render the 3-D scene.png (OSMesa)");
  cmd->callback([args] { Render(*args); });
}

}  // namespace app
