// Tests fusion/gravity_level: the accelerometer's tilt of a tilted odometry frame over a window
// of general motion (accelerating and turning), exact to first order in the tilt.
#include "fusion/gravity_level.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace fusion {
namespace {

constexpr double kG = 9.80665;

// The truth: a body accelerating along x, swinging sideways and bobbing, turning at 0.3 rad/s
// with a small pitch; v(t) = (0.5 t, cos t - 1, 0.05 sin 2t).
Eigen::Vector3d Velocity(double t) { return {0.5 * t, std::cos(t) - 1.0, 0.05 * std::sin(2.0 * t)}; }
Eigen::Vector3d Acceleration(double t) { return {0.5, -std::sin(t), 0.1 * std::cos(2.0 * t)}; }
Eigen::Matrix3d Attitude(double t) {
  return (Eigen::AngleAxisd(0.3 * t, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(0.02 * std::sin(t), Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}

TEST(LevelWindow, ReadsTheOdometryFramesTiltWhateverTheMotion) {
  // The odometry frame is tilted by e: its attitudes and velocities are the truth's turned by
  // exp(-e). The window reads (-e_y, e_x); its velocities' tilt cancels the motion's.
  const Eigen::Vector3d e(0.004, -0.003, 0.0);
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(-e.norm(), e.normalized()).toRotationMatrix();
  LevelWindow w;
  w.Start(0.0, tilt * Velocity(0.0));
  const double dt = 0.005;
  for (double t = 0.0; t < 6.0 - 1e-9; t += dt) {
    const double tm = t + 0.5 * dt;  // midpoint samples
    const Eigen::Vector3d f = Attitude(tm).transpose() * (Acceleration(tm) + Eigen::Vector3d(0, 0, kG));
    w.Add(dt, tilt * Attitude(tm), f);
  }
  LevelSample s;
  EXPECT_FALSE(w.Finish(4.0, tilt * Velocity(4.0), 8.0, kG, 0.0, 0.01, &s));  // too short
  ASSERT_TRUE(w.Finish(6.0, tilt * Velocity(6.0), 5.0, kG, 60e-6 * kG, 0.01, &s));
  // Second order in e: g |e|^2 ~ 2.5e-4 m/s^2 horizontal at most, 2.5e-5 rad.
  EXPECT_NEAR(s.z.x(), -e.y(), 3e-5);
  EXPECT_NEAR(s.z.y(), e.x(), 3e-5);
  EXPECT_NEAR(s.duration_s, 6.0, 1e-9);
  const double expected_r =
      (std::pow(60e-6 * kG, 2) / 6.0 + 2.0 * 0.01 * 0.01 / 36.0) / (kG * kG);
  EXPECT_NEAR(s.r, expected_r, 1e-15);
  // The mean attitude: a turn of 1.8 rad averaged, shorter than a rotation.
  EXPECT_LT(s.R_mean(0, 0), 0.7);
  // The next window starts at the end of this one.
  EXPECT_TRUE(w.started());
  EXPECT_FALSE(w.Finish(7.0, tilt * Velocity(7.0), 5.0, kG, 0.0, 0.01, &s));
}

TEST(LevelWindow, AWindowWithoutSamplesOrAVelocityNotFiniteGivesNothing) {
  LevelWindow w;
  LevelSample s;
  // Not started: the first Finish starts it.
  EXPECT_FALSE(w.Finish(0.0, Eigen::Vector3d::Zero(), 1.0, kG, 0.0, 0.01, &s));
  EXPECT_TRUE(w.started());
  EXPECT_FALSE(w.Finish(5.0, Eigen::Vector3d::Zero(), 1.0, kG, 0.0, 0.01, &s));  // no samples
  w.Add(0.01, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, std::nan("")));
  EXPECT_FALSE(w.Finish(5.0, Eigen::Vector3d::Constant(std::nan("")), 1.0, kG, 0.0, 0.01, &s));
}

}  // namespace
}  // namespace fusion
