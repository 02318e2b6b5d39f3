// Sensor extrinsics of the robot: the single source read by both the simulator and the fusion core.
//
// Defaults are the paper's Table 1 (Sun et al., Remote Sensing 2024, 16, 2907, OrchardSet):
//   LiDAR  X_body,LiDAR = (0, 0, 0,          roll 0,   pitch 0, yaw 0)
//   IMU    X_body,IMU   = (0.280, 0, 0.623,  roll 180, pitch 0, yaw 180)
//   INS    X_body,INS   = (0.154, 0.020, 0.623, roll 180, pitch 0, yaw 180)
// Table 1 does not say in which direction the 0.623 m points. We read it physically: the LiDAR
// sits on a mast 0.623 m above the IMU and the INS/GNSS box on the chassis, so in the body frame
// (x forward, y left, z up) both are at z = -0.623 m. The x/y offsets are taken as given, in body
// axes. Rotations: R = Rz(yaw) * Ry(pitch) * Rx(roll) = diag(-1, 1, -1) for roll = yaw = 180 deg:
// the IMU's x points backward and its z down.
// Table 1 puts the body origin at the LiDAR, while the paper's section 2 puts it at the centre of
// mass: with the literal Table 1 the body origin is the LiDAR; the simulator places the robot's
// centre of mass below it (see sim/mjcf.cc).
#pragma once

#include <Eigen/Geometry>

#include "common/units.h"

namespace fusion {

// Rotation from roll/pitch/yaw in radians, R = Rz(yaw) * Ry(pitch) * Rx(roll).
inline Eigen::Matrix3d RotationFromRpy(double roll_rad, double pitch_rad, double yaw_rad) {
  return (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

inline Eigen::Isometry3d MakePose(const Eigen::Vector3d& t_m,
                                  double roll_rad,
                                  double pitch_rad,
                                  double yaw_rad) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = RotationFromRpy(roll_rad, pitch_rad, yaw_rad);
  T.translation() = t_m;
  return T;
}

struct Extrinsics {
  // Table 1, LiDAR row.
  Eigen::Isometry3d T_body_lidar = Eigen::Isometry3d::Identity();
  // Table 1, IMU row (z sign: see header comment).
  Eigen::Isometry3d T_body_imu =
      MakePose({0.280, 0.0, -0.623}, glio::units::kPi, 0.0, glio::units::kPi);
  // Table 1, INS row: the GNSS antenna phase centre as the INS reports it.
  Eigen::Isometry3d T_body_antenna =
      MakePose({0.154, 0.020, -0.623}, glio::units::kPi, 0.0, glio::units::kPi);
};

}  // namespace fusion
