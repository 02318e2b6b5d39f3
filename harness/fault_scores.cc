// Injected versus detected, and error/recovery per injected fault (see fault_scores.h).
#include "harness/fault_scores.h"

#include <fmt/format.h>

#include <algorithm>
#include <vector>

namespace harness {

namespace {

// One of the core's counters, by its report.json name (faults.<name>).
struct Counter {
  const char* name;
  int (*read)(const feed::CoreCounters&);
};

template <int fusion::FaultCounters::*kMember>
int FaultCount(const feed::CoreCounters& c) {
  return c.faults.*kMember;
}

template <int fusion::GnssCounters::*kMember>
int GnssCount(const feed::CoreCounters& c) {
  return c.gnss.*kMember;
}

// The core's counters that detect a fault of this kind (none: no detector in the core). A GNSS
// fault is caught by the 5 m health check (gnss_jumps) or, with gnss_fusion: filter, by the
// filter's innovation and displacement gates (fusion/gnss_filter.h): a false fix a few
// decimetres off passes the health check and is rejected there.
std::vector<Counter> DetectingCounters(const FaultConfig& f) {
  using C = fusion::FaultCounters;
  using G = fusion::GnssCounters;
  const std::vector<Counter> gnss = {
      {"gnss_jumps", &FaultCount<&C::gnss_jumps>},
      {"gnss_rejected_innovation", &GnssCount<&G::rejected_innovation>},
      {"gnss_rejected_displacement", &GnssCount<&G::rejected_displacement>}};
  switch (f.kind) {
    case FaultKind::kGnssJump:
    case FaultKind::kGnssFalseFix:
      return gnss;
    case FaultKind::kImuGap:
      return {{"imu_gaps", &FaultCount<&C::imu_gaps>}};
    case FaultKind::kClockJump:
    case FaultKind::kMessageDrop:
    case FaultKind::kMessageDuplicate:
    case FaultKind::kMessageReorder:
      switch (f.sensor) {
        case FaultSensor::kImu:
          return {{"out_of_order_imu", &FaultCount<&C::out_of_order_imu>},
                  {"imu_gaps", &FaultCount<&C::imu_gaps>}};
        case FaultSensor::kGnss: {
          std::vector<Counter> list = {{"out_of_order_gnss", &FaultCount<&C::out_of_order_gnss>}};
          list.insert(list.end(), gnss.begin(), gnss.end());
          return list;
        }
        case FaultSensor::kLidar:
          return {{"out_of_order_scans", &FaultCount<&C::out_of_order_scans>},
                  {"lidar_gaps", &FaultCount<&C::lidar_gaps>}};
      }
      return {};
    case FaultKind::kImuSpike:
    case FaultKind::kImuSaturation:
      return {{"imu_inconsistent", &FaultCount<&C::imu_inconsistent>}};
    case FaultKind::kLidarBlackout:
      return {{"lidar_gaps", &FaultCount<&C::lidar_gaps>}};
    case FaultKind::kLidarPartial:
      return {};
  }
  return {};
}

}  // namespace

std::string DetectorOf(const FaultConfig& f) {
  std::string names;
  for (const Counter& k : DetectingCounters(f))
    names += (names.empty() ? "" : "+") + std::string(k.name);
  return names;
}

bool ModeReads(const FaultConfig& f, fusion::Mode mode) {
  const FaultSensor sensor = AffectedSensor(f);
  if (sensor == FaultSensor::kGnss) return fusion::UsesGnss(mode);
  if (sensor == FaultSensor::kImu) return mode != fusion::Mode::kLo;
  return fusion::UsesLidar(mode);
}

FaultTally::FaultTally(const std::vector<FaultConfig>& faults, fusion::Mode mode)
    : faults_(faults), mode_(mode), detected_(faults.size(), 0) {
  for (const FaultConfig& f : faults_) {
    counters_.emplace_back();
    for (const Counter& k : DetectingCounters(f)) counters_.back().push_back(k.read);
  }
}

void FaultTally::Observe(double t_s,
                         const feed::CoreCounters& before,
                         const feed::CoreCounters& after) {
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultConfig& f = faults_[i];
    if (t_s < f.start_s || t_s > f.start_s + f.duration_s + kDetectionGrace_s) continue;
    if (!ModeReads(f, mode_)) continue;
    for (const auto read : counters_[i]) detected_[i] += read(after) - read(before);
  }
}

FaultScore ScoreFault(const FaultConfig& f,
                      const std::vector<reports::ErrorRow>& errors,
                      const std::string& mode) {
  FaultScore s;
  const double end_s = f.start_s + f.duration_s;
  for (const reports::ErrorRow& r : errors) {
    if (r.mode != mode) continue;
    if (r.t_s >= f.start_s - kBaselineWindow_s && r.t_s < f.start_s) {
      s.baseline_error_m = std::max(s.baseline_error_m, r.trans_err_m);
    }
    if (r.t_s >= f.start_s && r.t_s <= end_s + kRecoveryWindow_s) {
      s.max_error_m = std::max(s.max_error_m, r.trans_err_m);
    }
  }
  const double threshold_m = s.baseline_error_m + kRecoveryMargin_m;
  for (const reports::ErrorRow& r : errors) {
    if (r.mode != mode || r.t_s < end_s || r.t_s > end_s + kRecoveryWindow_s) continue;
    if (r.trans_err_m <= threshold_m) {
      s.recovery_s = r.t_s - end_s;
      break;
    }
  }
  return s;
}

void AddInjectionReport(const std::vector<InjectedFault>& injected,
                        const std::vector<int>& detected,
                        const std::vector<reports::ErrorRow>& errors,
                        const std::string& mode,
                        fusion::Mode m,
                        nlohmann::ordered_json* faults_json,
                        std::vector<std::string>* failed) {
  if (injected.empty()) return;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  int total_injected = 0, total_detected = 0;
  for (std::size_t i = 0; i < injected.size(); ++i) {
    const FaultConfig& f = injected[i].config;
    const FaultScore score = ScoreFault(f, errors, mode);
    const bool reads = ModeReads(f, m);
    const std::string detector = DetectorOf(f);
    nlohmann::ordered_json j;
    j["index"] = i;
    j["kind"] = ToString(f.kind);
    j["sensor"] = ToString(AffectedSensor(f));
    j["start_s"] = f.start_s;
    j["end_s"] = f.start_s + f.duration_s;
    j["injected"] = injected[i].messages;
    j["detected"] = detected.at(i);
    j["detector"] = !reads             ? "n/a (the mode does not read this sensor)"
                    : detector.empty() ? "none (no detector in the core)"
                                       : detector;
    j["baseline_error_m"] = score.baseline_error_m;
    j["max_error_m"] = score.max_error_m;
    j["recovery_s"] = score.recovery_s ? nlohmann::ordered_json(*score.recovery_s)
                                       : nlohmann::ordered_json(nullptr);
    if (f.max_error_m >= 0.0) {
      const bool ok = score.max_error_m <= f.max_error_m;
      j["max_error_m_max"] = {{"max", f.max_error_m}, {"passed", ok}};
      if (!ok) {
        failed->push_back(fmt::format("{}: faults.{} ({}) max_error_m = {:.4g} exceeds {:.4g}",
                                      mode, i, ToString(f.kind), score.max_error_m, f.max_error_m));
      }
    }
    if (f.recovery_s_max >= 0.0) {
      const bool ok = score.recovery_s && *score.recovery_s <= f.recovery_s_max;
      j["recovery_s_max"] = {{"max", f.recovery_s_max}, {"passed", ok}};
      if (!ok) {
        failed->push_back(fmt::format(
            "{}: faults.{} ({}) recovery_s = {} exceeds {:.4g}", mode, i, ToString(f.kind),
            score.recovery_s ? fmt::format("{:.4g}", *score.recovery_s) : std::string("never"),
            f.recovery_s_max));
      }
    }
    if (f.detected_min >= 0 && reads) {
      const bool ok = detected.at(i) >= f.detected_min;
      j["detected_min"] = {{"min", f.detected_min}, {"passed", ok}};
      if (!ok) {
        failed->push_back(fmt::format("{}: faults.{} ({}) detected = {} is below {}", mode, i,
                                      ToString(f.kind), detected.at(i), f.detected_min));
      }
    }
    total_injected += injected[i].messages;
    total_detected += detected.at(i);
    list.push_back(j);
  }
  (*faults_json)["injected"] = list;
  (*faults_json)["injection"] = {{"faults", injected.size()},
                                 {"messages_injected", total_injected},
                                 {"detected", total_detected}};
}

}  // namespace harness
