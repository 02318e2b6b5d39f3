// What a mode (a built-in fusion mode or an external estimator) uses, looked up by its name, so
// the scoring stays generic over the mode list: recovery after a GNSS outage is scored only for
// modes that use GNSS, anchored ATE is their headline, and posyaw alignment is the default for
// modes that use an IMU (gravity makes roll and pitch observable; only yaw and position drift).
#pragma once

#include <string>

#include "metrics/metrics_align.h"

namespace metrics {

struct ModeTraits {
  bool uses_gnss = true;
  bool uses_imu = true;
};

// glio and gnss use GNSS and the IMU, lio the IMU, lo neither. Any other name (an external
// estimator) is taken to use both: its recovery is scored and its headline is anchored.
inline ModeTraits TraitsOf(const std::string& mode) {
  if (mode == "lio") return {false, true};
  if (mode == "lo") return {false, false};
  return {true, true};
}

// A name for a mode the user adds (--external, glio score): 1-64 letters, digits, _ or -, as it
// becomes a file-name part (est_<name>.tum) and a JSON key.
inline bool IsValidModeName(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

// posyaw for modes with an IMU, se3 otherwise (evo's -a for LiDAR-only odometry).
inline AlignMode DefaultAlignment(const ModeTraits& traits) {
  return traits.uses_imu ? AlignMode::kPosYaw : AlignMode::kSe3;
}

}  // namespace metrics
