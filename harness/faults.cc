// Fault injection on the message stream (see faults.h). Each fault acts only on messages
// published inside [start_s, start_s + duration_s); probabilistic kinds draw from a hash of
// (seed, fault index, per-sensor message counter), so the same scenario and seed inject the
// same faults whatever the thread count.
#include "harness/faults.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "common/units.h"
#include "reports/tum_io.h"

using glio::units::kDegToRad;

namespace harness {

namespace {

// WGS-84 semi-major axis (NIMA TR8350.2): metres to degrees of latitude/longitude near the
// fix; the offsets are metres, so the spherical approximation is ample.
constexpr double kEarthRadius_m = 6378137.0;
// RTK fixed: 2 cm horizontal, 4 cm vertical standard deviation (assumption, typical receiver
// specification, e.g. u-blox ZED-F9P datasheet: 0.01 m + 1 ppm CEP) for a false fix's covariance.
constexpr double kFixedSigmaH_m = 0.02;
constexpr double kFixedSigmaV_m = 0.04;

int SensorOf(const sim::Message& m) {
  if (sim::Get<fusion::ImuSample>(m) != nullptr) return 0;
  if (sim::Get<fusion::GnssFix>(m) != nullptr) return 1;
  if (sim::Get<fusion::PointCloud>(m) != nullptr) return 2;
  return -1;
}

int SensorIndex(FaultSensor s) {
  switch (s) {
    case FaultSensor::kImu:
      return 0;
    case FaultSensor::kGnss:
      return 1;
    case FaultSensor::kLidar:
      return 2;
  }
  return 0;
}

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// East/north offset of a fault, metres.
Eigen::Vector3d OffsetEnu(const FaultConfig& f) {
  const double az = f.azimuth_deg * kDegToRad;
  return Eigen::Vector3d(f.offset_m * std::sin(az), f.offset_m * std::cos(az), 0.0);
}

void ShiftFix(const Eigen::Vector3d& enu_m, fusion::GnssFix* fix) {
  fix->lat_deg += enu_m.y() / kEarthRadius_m / kDegToRad;
  fix->lon_deg += enu_m.x() / (kEarthRadius_m * std::cos(fix->lat_deg * kDegToRad)) / kDegToRad;
  fix->alt_m += enu_m.z();
}

// Removes the points whose azimuth lies in [start, start + width) degrees; true if any did.
bool RemoveSector(double start_deg, double width_deg, fusion::PointCloud* c) {
  const std::size_t n = c->points_lidar.size();
  const bool t = c->time_offset_s.size() == n, r = c->ring.size() == n,
             in = c->intensity.size() == n;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f& p = c->points_lidar[i];
    const double az =
        std::atan2(static_cast<double>(p.y()), static_cast<double>(p.x())) / kDegToRad;
    const double rel = std::fmod(std::fmod(az - start_deg, 360.0) + 360.0, 360.0);
    if (rel < width_deg) continue;
    c->points_lidar[kept] = p;
    if (t) c->time_offset_s[kept] = c->time_offset_s[i];
    if (r) c->ring[kept] = c->ring[i];
    if (in) c->intensity[kept] = c->intensity[i];
    ++kept;
  }
  c->points_lidar.resize(kept);
  if (t) c->time_offset_s.resize(kept);
  if (r) c->ring.resize(kept);
  if (in) c->intensity.resize(kept);
  return kept < n;
}

bool Clip(double limit, Eigen::Vector3d* v) {
  const Eigen::Vector3d clipped = v->cwiseMax(-limit).cwiseMin(limit);
  const bool changed = clipped != *v;
  *v = clipped;
  return changed;
}

}  // namespace

const char* ToString(FaultKind kind) {
  switch (kind) {
    case FaultKind::kGnssJump:
      return "gnss_jump";
    case FaultKind::kGnssFalseFix:
      return "gnss_false_fix";
    case FaultKind::kImuGap:
      return "imu_gap";
    case FaultKind::kImuSpike:
      return "imu_spike";
    case FaultKind::kImuSaturation:
      return "imu_saturation";
    case FaultKind::kLidarBlackout:
      return "lidar_blackout";
    case FaultKind::kLidarPartial:
      return "lidar_partial";
    case FaultKind::kClockJump:
      return "clock_jump";
    case FaultKind::kMessageDrop:
      return "message_drop";
    case FaultKind::kMessageDuplicate:
      return "message_duplicate";
    case FaultKind::kMessageReorder:
      return "message_reorder";
  }
  return "?";
}

const char* ToString(FaultSensor sensor) {
  switch (sensor) {
    case FaultSensor::kImu:
      return "imu";
    case FaultSensor::kGnss:
      return "gnss";
    case FaultSensor::kLidar:
      return "lidar";
  }
  return "?";
}

FaultSensor AffectedSensor(const FaultConfig& f) {
  switch (f.kind) {
    case FaultKind::kGnssJump:
    case FaultKind::kGnssFalseFix:
      return FaultSensor::kGnss;
    case FaultKind::kImuGap:
    case FaultKind::kImuSpike:
    case FaultKind::kImuSaturation:
      return FaultSensor::kImu;
    case FaultKind::kLidarBlackout:
    case FaultKind::kLidarPartial:
      return FaultSensor::kLidar;
    default:
      return f.sensor;
  }
}

FaultInjector::FaultInjector(const std::vector<FaultConfig>& faults, std::uint64_t seed)
    : faults_(faults), seed_(seed), messages_(faults.size(), 0) {}

bool FaultInjector::Active(const FaultConfig& f, double t_s) const {
  return t_s >= f.start_s && t_s < f.start_s + f.duration_s;
}

bool FaultInjector::Draw(int fault, std::uint64_t counter) const {
  const double p = faults_[static_cast<std::size_t>(fault)].probability;
  if (p >= 1.0) return true;
  const std::uint64_t h = SplitMix64(
      seed_ ^ SplitMix64(static_cast<std::uint64_t>(fault) * 0x100000001B3ull ^ counter));
  return static_cast<double>(h >> 11) * 0x1.0p-53 < p;
}

void FaultInjector::Log(double t_s, int fault, const char* action) {
  ++messages_[static_cast<std::size_t>(fault)];
  events_.push_back({t_s, fault, action});
}

// What fault `fault` does to message *m of `sensor` (its `counter`-th): alters it in place, or
// marks it dropped, duplicated or held in `actions`; logs what it did.
void FaultInjector::Apply(
    int fault, int sensor, std::uint64_t counter, sim::Message* m, Actions* actions) {
  const FaultConfig& f = faults_[static_cast<std::size_t>(fault)];
  const int i = fault;
  const bool on_sensor = SensorIndex(f.sensor) == sensor;
  switch (f.kind) {
    case FaultKind::kGnssJump:
    case FaultKind::kGnssFalseFix:
      if (auto* fix = sim::Get<fusion::GnssFix>(m);
          fix && fix->status != fusion::GnssStatus::kNone) {
        const Eigen::Vector3d enu = OffsetEnu(f);
        ShiftFix(enu, fix);
        pending_truth_t_s_ = fix->t_s;
        pending_truth_offset_enu_m_ = enu;
        pending_truth_fixed_ = f.kind == FaultKind::kGnssFalseFix;
        if (pending_truth_fixed_) {
          fix->status = fusion::GnssStatus::kFixed;
          fix->position_cov_enu_m2 =
              Eigen::Vector3d(kFixedSigmaH_m * kFixedSigmaH_m, kFixedSigmaH_m * kFixedSigmaH_m,
                              kFixedSigmaV_m * kFixedSigmaV_m)
                  .asDiagonal();
        }
        Log(m->t_s, i, pending_truth_fixed_ ? "false fix" : "offset");
      }
      break;
    case FaultKind::kImuGap:
      if (sensor == 0) {
        actions->drop = true;
        Log(m->t_s, i, "dropped");
      }
      break;
    case FaultKind::kImuSpike:
      if (auto* imu = sim::Get<fusion::ImuSample>(m)) {
        imu->accel_mps2.x() += f.spike_accel_mps2;
        Log(m->t_s, i, "spike");
      }
      break;
    case FaultKind::kImuSaturation:
      if (auto* imu = sim::Get<fusion::ImuSample>(m)) {
        const bool a = Clip(f.saturation_accel_mps2, &imu->accel_mps2);
        const bool g = Clip(f.saturation_gyro_radps, &imu->gyro_radps);
        if (a || g) Log(m->t_s, i, "clipped");
      }
      break;
    case FaultKind::kLidarBlackout:
      if (sensor == 2) {
        actions->drop = true;
        Log(m->t_s, i, "dropped");
      }
      break;
    case FaultKind::kLidarPartial:
      if (auto* cloud = sim::Get<fusion::PointCloud>(m)) {
        if (RemoveSector(f.sector_start_deg, f.sector_width_deg, cloud)) {
          Log(m->t_s, i, "sector removed");
        }
      }
      break;
    case FaultKind::kClockJump:
      if (!on_sensor) break;
      if (auto* imu = sim::Get<fusion::ImuSample>(m)) imu->t_s += f.jump_s;
      if (auto* fix = sim::Get<fusion::GnssFix>(m)) fix->t_s += f.jump_s;
      if (auto* cloud = sim::Get<fusion::PointCloud>(m)) cloud->t_start_s += f.jump_s;
      Log(m->t_s, i, "stamp shifted");
      break;
    case FaultKind::kMessageDrop:
      if (on_sensor && Draw(i, counter)) {
        actions->drop = true;
        Log(m->t_s, i, "dropped");
      }
      break;
    case FaultKind::kMessageDuplicate:
      if (on_sensor && Draw(i, counter)) {
        actions->duplicate = true;
        Log(m->t_s, i, "duplicated");
      }
      break;
    case FaultKind::kMessageReorder:
      if (on_sensor && Draw(i, counter)) {
        actions->hold = true;
        Log(m->t_s, i, "held behind the next");
      }
      break;
  }
}

void FaultInjector::Push(const sim::Message& message, std::vector<sim::Message>* out) {
  const int sensor = SensorOf(message);
  if (sensor < 0) {
    // The GNSS truth of a fix that was offset: the reported error includes the injected offset,
    // so plots of the reported fixes show where the faulty fix was.
    sim::Message m = message;
    if (auto* gt = sim::Get<sim::GnssTruth>(&m); gt && gt->t_s == pending_truth_t_s_) {
      gt->error_enu_m += pending_truth_offset_enu_m_;
      if (pending_truth_fixed_) gt->state = fusion::GnssStatus::kFixed;
    }
    out->push_back(std::move(m));
    return;
  }
  const std::uint64_t counter = counter_[sensor]++;
  sim::Message m = message;
  Actions actions;
  for (std::size_t k = 0; k < faults_.size(); ++k) {
    if (!Active(faults_[k], m.t_s)) continue;
    Apply(static_cast<int>(k), sensor, counter, &m, &actions);
  }
  const bool drop = actions.drop, duplicate = actions.duplicate, hold = actions.hold;
  if (drop) return;
  const auto held = std::find(held_sensor_.begin(), held_sensor_.end(), sensor);
  if (hold && held == held_sensor_.end()) {
    held_.push_back(std::move(m));
    held_sensor_.push_back(sensor);
    return;
  }
  out->push_back(m);
  if (duplicate) out->push_back(m);
  if (held != held_sensor_.end()) {
    const auto at = held - held_sensor_.begin();
    out->push_back(std::move(held_[static_cast<std::size_t>(at)]));
    held_.erase(held_.begin() + at);
    held_sensor_.erase(held);
  }
}

void FaultInjector::Flush(std::vector<sim::Message>* out) {
  for (sim::Message& m : held_) out->push_back(std::move(m));
  held_.clear();
  held_sensor_.clear();
}

std::vector<InjectedFault> FaultInjector::Injected() const {
  std::vector<InjectedFault> out;
  for (std::size_t i = 0; i < faults_.size(); ++i) out.push_back({faults_[i], messages_[i]});
  return out;
}

std::vector<std::string> Validate(const std::vector<FaultConfig>& faults, double duration_s) {
  std::vector<std::string> errors;
  for (std::size_t i = 0; i < faults.size(); ++i) {
    const FaultConfig& f = faults[i];
    const std::string key = fmt::format("faults.{}.", i);
    if (!(f.duration_s > 0.0)) errors.push_back(key + "duration_s must be > 0");
    if (f.start_s + f.duration_s > duration_s) {
      errors.push_back(fmt::format("{}start_s + duration_s must be <= duration_s ({}), got {}", key,
                                   duration_s, f.start_s + f.duration_s));
    }
    const bool gnss = f.kind == FaultKind::kGnssJump || f.kind == FaultKind::kGnssFalseFix;
    if (gnss && !(f.offset_m > 0.0)) errors.push_back(key + "offset_m must be > 0");
    if (f.kind == FaultKind::kImuSpike && !(f.spike_accel_mps2 > 0.0)) {
      errors.push_back(key + "spike_accel_mps2 must be > 0");
    }
    if (f.kind == FaultKind::kLidarPartial && !(f.sector_width_deg > 0.0)) {
      errors.push_back(key + "sector_width_deg must be > 0");
    }
    if (f.kind == FaultKind::kClockJump && f.jump_s == 0.0) {
      errors.push_back(key + "jump_s must not be 0");
    }
    const bool message = f.kind == FaultKind::kMessageDrop ||
                         f.kind == FaultKind::kMessageDuplicate ||
                         f.kind == FaultKind::kMessageReorder;
    if (message && !(f.probability > 0.0)) errors.push_back(key + "probability must be > 0");
  }
  return errors;
}

void WriteFaultTruth(const std::string& dir,
                     const std::vector<InjectedFault>& injected,
                     const std::vector<FaultEvent>& events) {
  std::string faults = "index,kind,sensor,start_s,end_s,messages\n";
  for (std::size_t i = 0; i < injected.size(); ++i) {
    const FaultConfig& f = injected[i].config;
    faults +=
        fmt::format("{},{},{},{:.6f},{:.6f},{}\n", i, ToString(f.kind), ToString(AffectedSensor(f)),
                    f.start_s, f.start_s + f.duration_s, injected[i].messages);
  }
  reports::WriteFileAtomic((std::filesystem::path(dir) / "faults.csv").string(), faults);
  std::string log = "t_s,fault,kind,action\n";
  for (const FaultEvent& e : events) {
    log += fmt::format("{:.9f},{},{},{}\n", e.t_s, e.fault,
                       ToString(injected[static_cast<std::size_t>(e.fault)].config.kind), e.action);
  }
  reports::WriteFileAtomic((std::filesystem::path(dir) / "fault_events.csv").string(), log);
}

}  // namespace harness
