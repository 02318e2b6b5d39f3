// Wall-clock seconds since a steady-clock time point: the one timer of the run, feed and replay
// timings (output only, never used by an estimate).
#pragma once

#include <chrono>

namespace glio {

inline double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace glio
