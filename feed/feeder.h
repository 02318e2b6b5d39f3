// The feeder: hands the sensor-message stream, in its order and without look-ahead, to one or
// more estimators, timing every call and recording every GNSS fix offered with the core's health
// decision. The stream's source does not matter: the simulation loop (harness/loop.h) pushes
// sim::Next's sensor messages, a replay (replay/replay.h) the dataset reader's, so a recording
// replayed is fed exactly as the loop fed it. Needs no simulator and no dataset format.
//
//   feed::Feeder feeder;
//   feeder.Add({&estimator, &gnss_epochs, &fusion_wall_s});
//   for each message m published at t_s: feeder.Feed(m, t_s);
#pragma once

#include <functional>
#include <vector>

#include "feed/estimator.h"
#include "feed/sensor_message.h"
#include "fusion/odometry.h"
#include "metrics/metrics_outages.h"

namespace feed {

// What a GLIO core has counted: its faults and what it did with the fixes (the GNSS filter's
// rejections are there).
struct CoreCounters {
  fusion::FaultCounters faults;
  fusion::GnssCounters gnss;
};

// After a GLIO core took a message published at t_s: its counters before and after.
using FaultObserver =
    std::function<void(double t_s, const CoreCounters& before, const CoreCounters& after)>;

// One estimator the feeder serves and where it records what it saw.
struct FeedTarget {
  Estimator* estimator = nullptr;
  std::vector<metrics::GnssEpochRecord>* gnss = nullptr;  // every fix offered, in order
  double* fusion_wall_s = nullptr;                        // wall time inside the estimator
  // Set for a GLIO core whose counters are tallied (injected faults); empty: counters unread.
  FaultObserver observe_faults;
};

class Feeder {
 public:
  // Estimators are fed in the order they were added.
  void Add(FeedTarget target);
  // Hands `message`, published at t_s (the fault observers' time), to every estimator.
  void Feed(const SensorMessage& message, double t_s);
  // Wall time inside all estimators so far.
  double fusion_s() const { return fusion_s_; }

 private:
  struct Slot {
    FeedTarget target;
  };
  template <typename Fn>
  void Call(Slot* slot, double t_s, const Fn& add);
  void RecordEpoch(Slot* slot, const fusion::GnssFix& fix);

  std::vector<Slot> slots_;
  double fusion_s_ = 0.0;
};

}  // namespace feed
