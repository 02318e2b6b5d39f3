#include "harness/simulation.h"

#include "worlds/generate.h"

namespace harness {

sim::SimSetup MakeSimSetup(const Scenario& scenario) {
  sim::SimSetup setup;
  setup.robot = scenario.robot;
  setup.lidar = scenario.lidar;
  setup.imu = scenario.imu;
  setup.wind = scenario.wind;
  setup.gnss = scenario.gnss;
  setup.duration_s = scenario.duration_s;
  setup.seed = scenario.seed;
  return setup;
}

Simulation MakeSimulation(const Scenario& scenario) {
  const worlds::World world = worlds::GenerateWorld(scenario.world, scenario.route, scenario.seed);
  Simulation simulation;
  simulation.model = std::make_unique<const sim::SimModel>(world, MakeSimSetup(scenario));
  simulation.state = sim::MakeSimState(*simulation.model);
  return simulation;
}

}  // namespace harness
