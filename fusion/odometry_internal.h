// Helpers shared by the Odometry files (odometry*.cc); not part of the public interface.
#pragma once

#include <chrono>

namespace fusion {

using Clock = std::chrono::steady_clock;

// Milliseconds from a to b (stage timings of ScanRecord, output only).
inline double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

}  // namespace fusion
