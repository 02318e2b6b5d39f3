// What a GLIO core counted itself, from its records and counters, for a mode's report: the fusion
// time per scan, the map memory, the faults and the GNSS fixes accepted and rejected. Shared by
// the simulation loop (`glio run`) and the replay of a recording (`glio replay`).
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "fusion/odometry.h"
#include "reports/report_json.h"

namespace feed {

// The fusion time of each processed scan, from the core's own stage timer (a scan that waited
// for IMU data is timed in the call that processed it).
std::vector<double> ScanTimesMs(const std::vector<fusion::ScanRecord>& records);

// Local-map peak and final size and the keyframe map at the end, from the core's records.
reports::MemoryBlock MemoryFromRecords(const std::vector<fusion::ScanRecord>& records);

// The "faults" block of a mode's report: the core's fault counters and the rho fallbacks.
nlohmann::ordered_json FaultsJson(const fusion::FaultCounters& faults,
                                  const std::vector<fusion::ScanRecord>& records);

// What the core itself counted, into a mode's report: faults, map memory and the GNSS fixes it
// accepted and rejected.
void FillCoreCounts(const fusion::FaultCounters& faults,
                    const fusion::GnssCounters& gnss,
                    const std::vector<fusion::ScanRecord>& records,
                    reports::ModeReport* report);

}  // namespace feed
