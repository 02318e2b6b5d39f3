// Injected versus detected: for each injected fault, what the fusion core counted inside the
// fault's window (its fault and GNSS counters, read after every message), the largest error and the
// recovery time after the fault. "injected 30, detected 28" reads: the fault acted on 30
// messages and the core flagged 28 (e.g. fixes rejected by its GNSS health check).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "feed/feeder.h"
#include "fusion/config.h"
#include "fusion/odometry.h"
#include "harness/faults.h"
#include "reports/csv_io.h"

namespace harness {

// The core flags a gap at the first message after it and a scan at most one period late:
// detections up to this long after a fault's end are its own (assumption, 1 s covers both).
inline constexpr double kDetectionGrace_s = 1.0;
// Errors are scored from a fault's start to this long after its end (assumption: the
// observer converges within seconds; outage_60s recovers in <= 3 s).
inline constexpr double kRecoveryWindow_s = 5.0;
// Recovered: the error is back within this margin of its largest value in the 5 s before the
// fault (assumption: 0.1 m, above the few-centimetre noise of the estimates, well below a
// tree-row's 1-2 m half-width).
inline constexpr double kRecoveryMargin_m = 0.1;
inline constexpr double kBaselineWindow_s = 5.0;

// The core's counters that show a fault of this kind ("" when the core has no detector for it).
std::string DetectorOf(const FaultConfig& fault);
// False when the mode never reads the faulted sensor (lio/lo ignore GNSS, lo ignores the IMU).
bool ModeReads(const FaultConfig& fault, fusion::Mode mode);

// Counts, per fault, the core's detections inside its window.
class FaultTally {
 public:
  FaultTally(const std::vector<FaultConfig>& faults, fusion::Mode mode);
  // After the core has taken a message published at t_s, with its counters before and after.
  void Observe(double t_s, const feed::CoreCounters& before, const feed::CoreCounters& after);
  const std::vector<int>& detected() const { return detected_; }

 private:
  std::vector<FaultConfig> faults_;
  // Per fault: the counters DetectorOf names (read twice per message, so listed once).
  std::vector<std::vector<int (*)(const feed::CoreCounters&)>> counters_;
  fusion::Mode mode_;
  std::vector<int> detected_;
};

struct FaultScore {
  double baseline_error_m = 0.0;     // largest error in the 5 s before the fault
  double max_error_m = 0.0;          // from the start to kRecoveryWindow_s after the end
  std::optional<double> recovery_s;  // after the end; empty: not back within the window
};

// Scores one fault on one mode's per-timestamp errors (errors.csv rows; other modes ignored).
FaultScore ScoreFault(const FaultConfig& fault,
                      const std::vector<reports::ErrorRow>& errors,
                      const std::string& mode);

// The report.json block of one mode: faults.injected (one object per fault) and
// faults.injection (totals); appends the missed per-fault bounds to `failed`. `mode` names the
// mode's rows in `errors`; `core_mode` is its GLIO core's mode (which sensors it reads).
void AddInjectionReport(const std::vector<InjectedFault>& injected,
                        const std::vector<int>& detected,
                        const std::vector<reports::ErrorRow>& errors,
                        const std::string& mode,
                        fusion::Mode core_mode,
                        nlohmann::ordered_json* faults_json,
                        std::vector<std::string>* failed);

}  // namespace harness
