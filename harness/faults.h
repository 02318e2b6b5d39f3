// Fault injection: a filter on the time-ordered message stream between sim::Next and the
// estimators (the harness's feeder stage), never inside the sensor models. Every altered,
// dropped, duplicated or held message is logged with the fault that did it: the run's truth of
// what was injected, set beside what the core counted (harness/fault_scores.h).
//
//   FaultInjector injector(scenario.faults, scenario.seed);
//   while (auto msg = sim::Next(model, &state)) {
//     out.clear();
//     injector.Push(*msg, &out);
//     for (const sim::Message& m : out) Feed(m);
//   }
//   injector.Flush(&out);  // a message still held by message_reorder
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "harness/fault_config.h"
#include "sim/simulator.h"

namespace harness {

// One message a fault acted on.
struct FaultEvent {
  double t_s = 0.0;    // publish time of the message
  int fault = 0;       // index into the scenario's faults
  std::string action;  // "offset", "dropped", "duplicated", "held", "clipped", ...
};

// What was injected per fault (the truth log of faults.csv).
struct InjectedFault {
  FaultConfig config;
  int messages = 0;  // messages the fault acted on
};

// The sensor a fault acts on: fixed by the kind (GNSS, IMU or LiDAR faults) or its `sensor` key
// (clock_jump, message_drop/duplicate/reorder).
FaultSensor AffectedSensor(const FaultConfig& fault);

class FaultInjector {
 public:
  // `seed` drives the probabilistic kinds through counter-based hashing (deterministic, no
  // stream shared with the simulator).
  FaultInjector(const std::vector<FaultConfig>& faults, std::uint64_t seed);

  // Appends to `out` what the estimators receive for `message`: nothing, the message (possibly
  // altered), or more than one (a duplicate, or a message held before).
  void Push(const sim::Message& message, std::vector<sim::Message>* out);
  // Releases a message still held by message_reorder.
  void Flush(std::vector<sim::Message>* out);

  bool empty() const { return faults_.empty(); }
  const std::vector<FaultEvent>& events() const { return events_; }
  std::vector<InjectedFault> Injected() const;

 private:
  struct Actions {
    bool drop = false, duplicate = false, hold = false;
  };
  bool Active(const FaultConfig& f, double t_s) const;
  void Apply(int fault, int sensor, std::uint64_t counter, sim::Message* m, Actions* actions);
  bool Draw(int fault, std::uint64_t counter) const;
  void Log(double t_s, int fault, const char* action);

  std::vector<FaultConfig> faults_;
  std::uint64_t seed_;
  std::vector<int> messages_;  // per fault
  std::vector<FaultEvent> events_;
  std::uint64_t counter_[3] = {0, 0, 0};  // messages seen per sensor (the hash counter)
  std::vector<sim::Message> held_;        // message_reorder: at most one per sensor
  std::vector<int> held_sensor_;
  Eigen::Vector3d pending_truth_offset_enu_m_ = Eigen::Vector3d::Zero();
  bool pending_truth_fixed_ = false;
  double pending_truth_t_s_ = -1.0;
};

// faults.csv: index,kind,sensor,start_s,end_s,messages (one row per injected fault) and
// fault_events.csv: t_s,fault,kind,action (one row per message acted on). Throws
// std::runtime_error on I/O failure.
void WriteFaultTruth(const std::string& dir,
                     const std::vector<InjectedFault>& injected,
                     const std::vector<FaultEvent>& events);

}  // namespace harness
