// The simulator of a scenario, built in one place for every user (the loop, `glio record`,
// `glio run --sim-only`, the benchmarks): the world generated from the scenario's world, route and
// seed, the compiled sim::SimModel (which holds its own copy of the world) and a fresh state.
#pragma once

#include <memory>

#include "harness/scenario.h"
#include "sim/simulator.h"

namespace harness {

// The setup of the simulator for a scenario.
sim::SimSetup MakeSimSetup(const Scenario& scenario);

struct Simulation {
  std::unique_ptr<const sim::SimModel> model;  // model->world(), model->setup()
  sim::SimState state;
};

// Generates the world and builds the simulator of `scenario` (MakeSimSetup), ready for sim::Next.
Simulation MakeSimulation(const Scenario& scenario);

}  // namespace harness
