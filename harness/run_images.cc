// scene.png: a chase view of the robot at its final pose, truth in black and the estimates in
// their mode colours (the colours of reports/plots), anchored in the orchard frame.
#include "harness/run_images.h"

#include <cstdio>
#include <filesystem>

#include "harness/run.h"
#include "reports/plots.h"
#include "sim/render.h"

namespace harness {

namespace fs = std::filesystem;

namespace {

Eigen::Vector4f Rgba(const reports::Color& c) {
  return {static_cast<float>(c.r) / 255.0f, static_cast<float>(c.g) / 255.0f,
          static_cast<float>(c.b) / 255.0f, 1.0f};
}

}  // namespace

bool WriteScenePng(const Scenario& scenario,
                   const worlds::World& world,
                   const reports::Trajectory& truth,
                   const std::vector<std::pair<std::string, reports::Trajectory>>& estimates,
                   const std::string& png_path) {
  if (truth.empty()) return false;
  std::vector<sim::RenderPolyline> lines;
  sim::RenderPolyline truth_line;
  truth_line.points_world = truth.position_m;
  truth_line.rgba = {0.05f, 0.05f, 0.05f, 1.0f};
  truth_line.width_m = 0.07;
  lines.push_back(truth_line);
  int order = 0;
  for (const auto& [mode, trajectory] : estimates) {
    sim::RenderPolyline est;
    est.points_world = trajectory.position_m;
    est.rgba = Rgba(reports::ModeColor(mode, order++));
    est.width_m = 0.05;
    lines.push_back(est);
  }
  const sim::SimSetup setup = MakeSimSetup(scenario);
  std::string error;
  const sim::PhysicsModel physics =
      sim::BuildPhysicsModel(world, setup.robot, setup.extrinsics, &error);
  if (!physics.model) {
    std::fprintf(stderr, "warning: scene.png not drawn: %s\n", error.c_str());
    return false;
  }
  sim::RenderView view;
  view.kind = sim::RenderView::Kind::kChase;
  view.distance_m = 9.0;
  view.title = scenario.name + ": truth (black)";
  for (const auto& [mode, trajectory] : estimates) view.title += ", " + mode;
  if (!sim::RenderScenePng(world, physics, truth.Pose(truth.size() - 1), lines, view, png_path,
                           1280, 720, &error)) {
    std::fprintf(stderr, "warning: scene.png not drawn: %s\n", error.c_str());
    return false;
  }
  return true;
}

bool WriteRunImages(const Scenario& scenario,
                    const RunOutcome& outcome,
                    const std::string& out_dir) {
  std::vector<std::pair<std::string, reports::Trajectory>> estimates;
  for (const ModeRun& run : outcome.loop.modes) {
    estimates.emplace_back(run.mode, run.estimate_orchard);
  }
  return WriteScenePng(scenario, outcome.loop.world, outcome.loop.truth, estimates,
                       (fs::path(out_dir) / "scene.png").string());
}

}  // namespace harness
