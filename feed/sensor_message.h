// The message stream of the fusion core: one sensor message (an IMU sample, a GNSS fix or a
// LiDAR sweep) as a driver publishes it. The simulator (sim::Next), the dataset readers and
// writers (datasets/) and the feeder (feed/feeder.h) all speak this one type; the simulator's
// ground truth travels beside it (sim::Message), never inside it.
#pragma once

#include <variant>

#include "fusion/types.h"

namespace feed {

using SensorMessage = std::variant<fusion::ImuSample, fusion::GnssFix, fusion::PointCloud>;

}  // namespace feed
