// glio world: generate a scenario's orchard and export it for inspection: world.json, the meshes
// (ground.obj, trunks.obj, canopies.obj), the top-down map.png, the MuJoCo model world.xml and a
// rendered scene.png of the robot at its start.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <system_error>

#include "app/cli_common.h"
#include "common/seconds_since.h"
#include "fusion/extrinsics.h"
#include "reports/world_map.h"
#include "reports/world_writer.h"
#include "sim/mjcf.h"
#include "sim/render.h"
#include "worlds/generate.h"

namespace app {
namespace {

struct WorldArgs {
  ScenarioArgs scenario;
  std::string out_dir;
  bool render = true;
};

void WriteWorld(const WorldArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  const harness::Scenario scenario = LoadScenarioArgs(args.scenario);
  const std::filesystem::path dir(args.out_dir);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw glio::InputError("glio world: --out " + args.out_dir + ": cannot create the folder (" +
                               (ec ? ec.message() : std::string("not a folder")) + ")",
                           2);
  }

  const worlds::World world = worlds::GenerateWorld(scenario.world, scenario.route, scenario.seed);
  reports::WriteWorldJson(world, (dir / "world.json").string());
  reports::WriteWorldObj(world, dir.string());
  reports::DrawWorldMap(world, (dir / "map.png").string());
  std::string written = "world.json, ground.obj, trunks.obj, canopies.obj, map.png";

  const fusion::Extrinsics extrinsics;
  std::string error;
  if (!sim::WriteMjcf(world, scenario.robot, extrinsics, (dir / "world.xml").string(), &error)) {
    throw glio::InputError("glio world: " + error, 1);
  }
  written += ", world.xml";
  if (args.render) {
    if (!sim::RenderWorldPng(world, scenario.robot, extrinsics, (dir / "scene.png").string(), 1280,
                             720, &error)) {
      throw glio::InputError("glio world: " + error, 1);
    }
    written += ", scene.png";
  }

  const double wall_s = glio::SecondsSince(start);
  char seconds[32];
  std::snprintf(seconds, sizeof(seconds), "%.1f", wall_s);
  std::cout << "wrote " << (dir / "").string() << "{" << written << "}: " << world.trees.size()
            << " trees in " << world.rows.size() << " rows, a route of "
            << world.route.points.size() << " points, in " << seconds << " s\n";
}

}  // namespace

void RegisterWorld(CLI::App& app) {
  auto args = std::make_shared<WorldArgs>();
  CLI::App* cmd = app.add_subcommand(
      "world",
      "Generate the scenario's orchard and write world.json, meshes (.obj), map.png, the MuJoCo "
      "model world.xml and a rendered scene.png");
  AddScenarioArgs(cmd, &args->scenario, /*path_required=*/false);
  cmd->add_option("--out", args->out_dir, "Folder to write (created if missing)")
      ->type_name("DIR")
      ->required();
  cmd->add_flag("!--no-render", args->render, "Skip the off-screen rendered scene.png");
  cmd->callback([args] { WriteWorld(*args); });
}

}  // namespace app
