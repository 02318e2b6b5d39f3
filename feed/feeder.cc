#include "feed/feeder.h"

#include <chrono>
#include <optional>
#include <utility>

#include "common/seconds_since.h"

namespace feed {
using Clock = std::chrono::steady_clock;

void Feeder::Add(FeedTarget target) { slots_.push_back({std::move(target)}); }

// One timed call into an estimator; with a fault observer the core's counters are read before
// and after, so that each fault is credited with what the core counted.
template <typename Fn>
void Feeder::Call(Slot* slot, double t_s, const Fn& add) {
  Estimator& estimator = *slot->target.estimator;
  const fusion::Odometry* core = estimator.Core();
  const bool count = core != nullptr && static_cast<bool>(slot->target.observe_faults);
  CoreCounters before;
  if (count) before = {core->Faults(), core->GnssCounts()};
  const Clock::time_point f0 = Clock::now();
  add(estimator);
  const double dt = glio::SecondsSince(f0);
  if (slot->target.fusion_wall_s != nullptr) *slot->target.fusion_wall_s += dt;
  fusion_s_ += dt;
  if (count) slot->target.observe_faults(t_s, before, {core->Faults(), core->GnssCounts()});
}

// The fix as the run saw it, with the core's health decision (a GLIO core in a mode that uses
// GNSS: AddGnss's decision on this fix).
void Feeder::RecordEpoch(Slot* slot, const fusion::GnssFix& fix) {
  metrics::GnssEpochRecord epoch;
  epoch.t_s = fix.t_s;
  epoch.status = fix.status;
  epoch.clear_sats = fix.num_sats;
  const std::optional<fusion::GnssFixDecision> decision =
      slot->target.estimator->LastGnssDecision();
  if (decision && decision->outcome != fusion::GnssOutcome::kIgnored) {
    epoch.accepted = decision->accepted();
  }
  if (slot->target.gnss != nullptr) slot->target.gnss->push_back(epoch);
}

void Feeder::Feed(const SensorMessage& message, double t_s) {
  if (const auto* imu = std::get_if<fusion::ImuSample>(&message)) {
    for (Slot& s : slots_) Call(&s, t_s, [&](Estimator& e) { e.AddImu(*imu); });
  } else if (const auto* cloud = std::get_if<fusion::PointCloud>(&message)) {
    for (Slot& s : slots_) Call(&s, t_s, [&](Estimator& e) { e.AddScan(*cloud); });
  } else if (const auto* fix = std::get_if<fusion::GnssFix>(&message)) {
    for (Slot& s : slots_) {
      Call(&s, t_s, [&](Estimator& e) { e.AddGnss(*fix); });
      RecordEpoch(&s, *fix);
    }
  }
}

}  // namespace feed
