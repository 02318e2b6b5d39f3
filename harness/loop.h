// The simulation-in-the-loop: steps the simulator and feeds every sensor message (feed/feeder.h),
// in time order and without look-ahead, to one fusion::Odometry per mode (simulate once, fuse N
// times: all modes see the very same sensor data). Collects the ground truth, each mode's estimate,
// the GNSS epochs with the core's health decisions and the per-scan records.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "feed/estimator.h"
#include "fusion/config.h"
#include "fusion/odometry.h"
#include "harness/faults.h"
#include "harness/scenario.h"
#include "harness/simulation.h"
#include "metrics/metrics_outages.h"
#include "reports/csv_io.h"
#include "reports/report_json.h"
#include "reports/tum_io.h"
#include "sim/simulator.h"
#include "worlds/world.h"

namespace harness {

// Parses a built-in mode name (glio | lio | lo | gnss); throws glio::InputError otherwise.
fusion::Mode ParseMode(const std::string& name);
// The built-in mode of that name; empty for any other name (an external estimator's).
std::optional<fusion::Mode> FindMode(const std::string& name);

// One fusion mode's result.
struct ModeRun {
  std::string mode;
  reports::Trajectory estimate_world;    // the core's output, its world frame W (est.tum)
  reports::Trajectory estimate_orchard;  // the same, anchored in the orchard frame (below)
  Eigen::Isometry3d T_orchard_world = Eigen::Isometry3d::Identity();
  // A built-in core that uses GNSS: the same in the orchard frame through its own T_W_G, with no
  // anchor (replay/gnss_frame.h); empty for the others and before the core had T_W_G.
  reports::Trajectory estimate_gnss_frame;
  std::vector<fusion::ScanRecord> records;
  fusion::FaultCounters faults;
  fusion::GnssCounters gnss_counts;
  std::vector<metrics::GnssEpochRecord> gnss;  // every epoch, with this mode's health decision
  std::vector<double> scan_ms;                 // feed::ScanTimesMs(records)
  std::vector<int> faults_detected;  // per injected fault: the core's counts in its window
  double fusion_wall_s = 0.0;
  // The GLIO core's mode; empty for an in-process estimator of the user.
  std::optional<fusion::Mode> core_mode;
};

struct LoopResult {
  worlds::World world;
  reports::Trajectory truth;              // body pose, orchard frame, truth rate (>= 100 Hz)
  std::vector<reports::GnssPoint> fixes;  // reported fixes in the orchard frame
  std::vector<sim::GnssTruth> gnss_truth;
  std::vector<ModeRun> modes;
  std::vector<InjectedFault> injected;   // the scenario's faults and what each acted on
  std::vector<FaultEvent> fault_events;  // every message a fault acted on
  int imu_messages = 0;
  int scans = 0;
  double sim_s = 0.0;
  double wall_s = 0.0;
  double sim_only_wall_s = 0.0;  // wall time outside the fusion cores
};

struct LoopOptions {
  std::vector<fusion::Mode> modes = {fusion::Mode::kGlio};
  std::vector<feed::InProcessEstimator> in_process;  // run after the modes, on the same messages
  // Called now and then with the sim time reached and the wall time so far.
  std::function<void(double sim_t_s, double wall_s)> on_progress;
};

// Builds the world and the simulator from the scenario and runs the loop to duration_s.
LoopResult RunLoop(const Scenario& scenario, const LoopOptions& options);

}  // namespace harness
