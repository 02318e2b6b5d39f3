// Physical plausibility of recorded sensor data. A value no sensor of its kind can give (far
// beyond any full-scale range, non-finite, a non-rotation) is either dropped and counted as a
// repair (IMU samples, per-point times: one bad sample must not end a long recording) or rejects
// the dataset with exit 2 naming the file, line and field (GNSS fixes, extrinsics, rates: there
// is no sensible repair for a latitude of 95 degrees).
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "fusion/types.h"

namespace datasets {

// Bounds far beyond every IMU of the kind (not its range: a saturating sample within the range
// is real data). Source: the largest full-scale ranges of MEMS IMUs on field robots, +-16 g
// accelerometer / +-2000 deg/s gyro (Bosch BMI088 datasheet: accel up to +-24 g, gyro
// +-2000 deg/s; TDK ICM-42688-P datasheet: +-16 g, +-2000 deg/s; Xsens MTi-630: +-16 g,
// +-2000 deg/s); 10x that is assumed "impossible".
inline constexpr double kImpossibleAccel_mps2 = 10.0 * 24.0 * 9.80665;  // 2354 m/s^2
inline constexpr double kImpossibleGyro_radps = 10.0 * 2000.0 * 3.14159265358979323846 / 180.0;

// GNSS: a receiver tracks at most a few hundred satellites (GPS + GLONASS + Galileo + BeiDou
// have ~130 in orbit; assumption: 255, the u-blox numSV field width, is the bound).
inline constexpr int kMaxSatellites = 255;
// Altitude bounds of a ground robot's antenna (assumption: Dead Sea shore -430 m to above
// Everest, with margin).
inline constexpr double kMinAltitude_m = -1000.0;
inline constexpr double kMaxAltitude_m = 10000.0;

// Per-point time offsets beyond this many sweep periods from the scan stamp are impossible for
// a spinning LiDAR (assumption: a sweep spans one period; ten leave room for driver stamping).
inline constexpr double kMaxPointTimePeriods = 10.0;

// "" when the sample is plausible, else the field and why ("accel: |a| = 1e+06 m/s^2 ...").
std::string ImpossibleImu(const fusion::ImuSample& s);

// "" when the fix is plausible, else the field and why ("latitude: 95 not in [-90, 90]").
std::string ImpossibleGnss(const fusion::GnssFix& f);

// "" when T is a finite rigid transform (orthonormal rotation, det +1), else why.
std::string ImpossiblePose(const Eigen::Isometry3d& T);

// "" when the LiDAR rate is usable (finite, in (0, 100] Hz), else why.
std::string ImpossibleLidarRate(double rate_hz);

// "" when a truth frame's geodetic origin is usable, else why: latitude within +-84 deg (the
// orchard's own bound, worlds/world_config.h: the Gauss-Krueger plane of the core's G holds
// there), longitude within +-180 deg, altitude within the antenna bounds above.
std::string ImpossibleTruthOrigin(const fusion::Geodetic& g);

}  // namespace datasets
