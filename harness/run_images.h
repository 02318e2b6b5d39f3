// The 3-D scene image of a run folder: scene.png, an off-screen MuJoCo render (OSMesa, no GPU)
// of the orchard with the ground truth and every mode's estimate drawn on the terrain. The 2-D
// plots and index.html are written by reports::WriteRunFolder.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "harness/scenario.h"
#include "reports/tum_io.h"
#include "worlds/world.h"

namespace harness {

struct RunOutcome;

// Renders scene.png of a finished run into out_dir. Failures (no GL context) are reported on
// stderr and leave the other files in place; returns false then.
bool WriteRunImages(const Scenario& scenario,
                    const RunOutcome& outcome,
                    const std::string& out_dir);

// The same from data read back from a run folder (`glio render --scene`).
bool WriteScenePng(const Scenario& scenario,
                   const worlds::World& world,
                   const reports::Trajectory& truth,
                   const std::vector<std::pair<std::string, reports::Trajectory>>& estimates,
                   const std::string& png_path);

}  // namespace harness
