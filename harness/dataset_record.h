// Recording a scenario: the simulator's message stream written to a dataset (ROS1 bag or
// KITTI-style folder) in the order sim::Next publishes it, the order the loop feeds the core,
// so that replaying the recording gives the loop's estimate bit for bit (replay/replay.h).
#pragma once

#include <cstddef>
#include <functional>

#include "datasets/dataset.h"
#include "harness/scenario.h"

namespace harness {

// Metadata of a recording of `scenario`: its LiDAR model and rate, the simulator's extrinsics,
// source "<name> seed <seed>".
datasets::DatasetMetadata RecordMetadata(const Scenario& scenario, datasets::CloudLayout layout);

struct RecordSummary {
  std::size_t messages = 0;  // IMU, GNSS and scans
  std::size_t imu = 0;
  std::size_t gnss = 0;
  std::size_t scans = 0;
  std::size_t points = 0;  // of all scans
  std::size_t truth = 0;
  double sim_s = 0.0;  // publish time of the last message
};

// Simulates the scenario and writes every sensor message and truth sample to `writer`, then
// closes it. `on_progress` (may be empty) gets the sim time and the scans written so far.
// Throws glio::InputError when writing fails.
RecordSummary RecordScenario(
    const Scenario& scenario,
    datasets::DatasetWriter* writer,
    const std::function<void(double sim_t_s, std::size_t scans)>& on_progress);

}  // namespace harness
