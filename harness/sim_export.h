// `glio run --sim-only`: simulate a scenario and write its sensor data and ground truth without
// the fusion core, as the KITTI-style folder of `glio record --format kitti` (of which it is the
// short form): the same writer (datasets/dataset.h, the folder's files listed there), the same
// messages in the same order (faults injected as the loop feeds them), so there is one sensor
// folder format, which `glio replay` reads back.
#pragma once

#include <functional>
#include <string>

#include "harness/scenario.h"

namespace harness {

struct SimExportSummary {
  int imu_samples = 0;
  int scans = 0;
  int gnss_fixes = 0;
  int truth_samples = 0;
  long long points = 0;
  double sim_s = 0.0;   // simulated time
  double wall_s = 0.0;  // wall-clock time of the simulation and writing
};

// Called now and then with the simulated time so far and the scenario duration.
using SimProgressFn = std::function<void(double sim_t_s, double duration_s)>;

// Generates the scenario's world, simulates it and writes the KITTI-style folder into out_dir
// (velodyne layout of the per-point times, created if missing). Returns false with `error` on an
// I/O failure.
bool WriteSimOnly(const Scenario& scenario,
                  const std::string& out_dir,
                  const SimProgressFn& progress,
                  SimExportSummary* summary,
                  std::string* error);

}  // namespace harness
