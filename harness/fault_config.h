// The scenario's `faults:` list: faults injected into the time-ordered sensor stream between the
// simulator and the estimators (harness/faults.h), each with a start and a duration. Off by
// default (an empty list): every scenario without a `faults:` block runs byte-identically.
//
// The magnitudes are the user's choice of test case, not realism parameters; the defaults are
// picked to be clearly faults for the core (sources and assumptions at each field).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace harness {

enum class FaultKind {
  kGnssJump,          // reported position offset by offset_m (the receiver's status unchanged)
  kGnssFalseFix,      // status forced to RTK fixed (cm covariance) with the position offset
  kImuGap,            // no IMU samples
  kImuSpike,          // spike_accel_mps2 added to the forward accelerometer axis
  kImuSaturation,     // accelerometer and gyro clipped at the saturation limits
  kLidarBlackout,     // no scans
  kLidarPartial,      // the points of an azimuth sector removed (mud on the window)
  kClockJump,         // `sensor`'s stamps shifted by jump_s
  kMessageDrop,       // each message of `sensor` dropped with `probability`
  kMessageDuplicate,  // each message of `sensor` delivered twice with `probability`
  kMessageReorder,    // each message of `sensor` held behind the next one with `probability`
};

enum class FaultSensor { kImu, kGnss, kLidar };

const char* ToString(FaultKind kind);
const char* ToString(FaultSensor sensor);

struct FaultConfig {
  FaultKind kind = FaultKind::kGnssJump;
  double start_s = 0.0;
  double duration_s = 1.0;
  FaultSensor sensor = FaultSensor::kImu;  // clock_jump, message_drop/duplicate/reorder
  // gnss_jump, gnss_false_fix. Default: assumption, twice the paper's GNSS health distance
  // d_G = 5 m (Sun et al. 2024, sec. 2.1 (3)) so that a working health check must see it.
  double offset_m = 10.0;
  double azimuth_deg = 90.0;  // direction of the offset, clockwise from north (90 = east)
  // imu_spike. Default: assumption, a 5 g shock (a wheel hitting a root), far above the
  // 0.1-0.5 g of driving.
  double spike_accel_mps2 = 50.0;
  // imu_saturation. Default: assumption, a +-2 g / +-250 deg/s range setting, the lowest of
  // common MEMS parts (TDK ICM-42688-P and Bosch BMI088 datasheets list +-2 g and +-125/250 dps).
  double saturation_accel_mps2 = 19.6;
  double saturation_gyro_radps = 4.36;
  // lidar_partial: the blocked sector in the LiDAR frame, azimuth atan2(y, x).
  double sector_start_deg = -45.0;
  double sector_width_deg = 90.0;
  double jump_s = 0.5;       // clock_jump
  double probability = 1.0;  // message_drop/duplicate/reorder
  // Per-fault bounds for every mode run (< 0: not checked): the largest error from the fault's
  // start to 5 s after its end, the time after its end until the error is back, and the fewest
  // detections (messages its detector counted, report.json faults.injected.N.detected) for a
  // mode that reads the faulted sensor: a fault the core must report, not only ride out.
  double max_error_m = -1.0;
  double recovery_s_max = -1.0;
  int detected_min = -1;
};

template <class V>
void VisitFields(FaultConfig& c, V& v) {
  v.Choice("kind", &c.kind,
           {{"gnss_jump", FaultKind::kGnssJump},
            {"gnss_false_fix", FaultKind::kGnssFalseFix},
            {"imu_gap", FaultKind::kImuGap},
            {"imu_spike", FaultKind::kImuSpike},
            {"imu_saturation", FaultKind::kImuSaturation},
            {"lidar_blackout", FaultKind::kLidarBlackout},
            {"lidar_partial", FaultKind::kLidarPartial},
            {"clock_jump", FaultKind::kClockJump},
            {"message_drop", FaultKind::kMessageDrop},
            {"message_duplicate", FaultKind::kMessageDuplicate},
            {"message_reorder", FaultKind::kMessageReorder}});
  v.Value("start_s", &c.start_s, 0.0, 1.0e6);
  v.Value("duration_s", &c.duration_s, 0.0, 1.0e6);
  v.Choice(
      "sensor", &c.sensor,
      {{"imu", FaultSensor::kImu}, {"gnss", FaultSensor::kGnss}, {"lidar", FaultSensor::kLidar}});
  v.Value("offset_m", &c.offset_m, 0.0, 1.0e5);
  v.Value("azimuth_deg", &c.azimuth_deg, 0.0, 360.0);
  v.Value("spike_accel_mps2", &c.spike_accel_mps2, 0.0, 1.0e4);
  v.Value("saturation_accel_mps2", &c.saturation_accel_mps2, 0.1, 1.0e3);
  v.Value("saturation_gyro_radps", &c.saturation_gyro_radps, 0.01, 100.0);
  v.Value("sector_start_deg", &c.sector_start_deg, -360.0, 360.0);
  v.Value("sector_width_deg", &c.sector_width_deg, 0.0, 360.0);
  v.Value("jump_s", &c.jump_s, -60.0, 60.0);
  v.Value("probability", &c.probability, 0.0, 1.0);
  v.Value("max_error_m", &c.max_error_m, -1.0, 1.0e4);
  v.Value("recovery_s_max", &c.recovery_s_max, -1.0, 1.0e5);
  v.Value("detected_min", &c.detected_min, -1, 1000000000);
}

// Cross-field rules: each fault within the run, with a magnitude that makes it a fault.
// Messages start with "faults.N.<key>" (the loader locates the key's line).
std::vector<std::string> Validate(const std::vector<FaultConfig>& faults, double duration_s);

}  // namespace harness
