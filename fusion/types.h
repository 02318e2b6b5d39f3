// Sensor message types of the fusion core: plain structs a real driver or the simulator fills.
// Frames and units follow DESIGN.md: SI units, seconds, radians; T_a_b maps frame b into frame a.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace fusion {

// One IMU measurement in the IMU frame (B).
struct ImuSample {
  double t_s = 0.0;                                      // stamp, seconds
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();  // specific force, IMU frame
  Eigen::Vector3d gyro_radps = Eigen::Vector3d::Zero();  // angular rate, IMU frame
};

// One LiDAR sweep in the LiDAR frame (L). Structure of arrays; all vectors have the same size.
// Point n was measured at t_start_s + time_offset_s[n].
struct PointCloud {
  double t_start_s = 0.0;
  std::vector<Eigen::Vector3f> points_lidar;  // x, y, z in metres, LiDAR frame
  std::vector<float> time_offset_s;           // per-point time since t_start_s, >= 0
  std::vector<std::uint16_t> ring;            // laser channel index
  std::vector<float> intensity;               // optional: empty or same size as points

  std::size_t size() const { return points_lidar.size(); }
  bool empty() const { return points_lidar.empty(); }
};

// Receiver solution type, as NavSatFix/NMEA GGA report it.
enum class GnssStatus : std::uint8_t { kNone = 0, kSingle = 1, kFloat = 2, kFixed = 3 };

// One GNSS position fix of the antenna (what a sensor_msgs/NavSatFix carries).
struct GnssFix {
  double t_s = 0.0;
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double alt_m = 0.0;  // ellipsoidal height
  GnssStatus status = GnssStatus::kNone;
  int num_sats = 0;
  Eigen::Matrix3d position_cov_enu_m2 = Eigen::Matrix3d::Identity();  // ENU covariance, m^2
};

// A geodetic position: WGS84 latitude, longitude (degrees) and ellipsoidal height (metres).
struct Geodetic {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double alt_m = 0.0;
};

// A timestamped rigid pose T_world_body.
struct StampedPose {
  double t_s = 0.0;
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
};

inline const char* ToString(GnssStatus s) {
  switch (s) {
    case GnssStatus::kNone:
      return "none";
    case GnssStatus::kSingle:
      return "single";
    case GnssStatus::kFloat:
      return "float";
    case GnssStatus::kFixed:
      return "fixed";
  }
  return "none";
}

}  // namespace fusion
