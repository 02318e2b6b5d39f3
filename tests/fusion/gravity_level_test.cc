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
Eigen::Vector3d Position(double t) {
  return {0.25 * t * t, std::sin(t) - t, -0.025 * std::cos(2.0 * t)};
}
Eigen::Vector3d Acceleration(double t) { return {0.5, -std::sin(t), 0.1 * std::cos(2.0 * t)}; }
Eigen::Matrix3d Attitude(double t) {
  return (Eigen::AngleAxisd(0.3 * t, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(0.02 * std::sin(t), Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}

TEST(LevelWindow, ReadsTheOdometryFramesTiltWhateverTheMotion) {
  // The odometry frame is tilted by e: its attitudes and positions are the truth's turned by
  // exp(-e). Sweep ends every 0.1 s, IMU samples at 200 Hz; the 5 s window's middle is the
  // sweep end at 2.5 s. It reads (-e_y, e_x): its positions' tilt cancels the motion's.
  const Eigen::Vector3d e(0.004, -0.003, 0.0);
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(-e.norm(), e.normalized()).toRotationMatrix();
  LevelWindow w;
  LevelWindowConfig c;
  c.window_s = 5.0;
  c.gravity_mps2 = kG;
  c.accel_noise_density_mps2_rthz = 60e-6 * kG;
  c.position_sigma_m = 0.005;
  c.max_turn_rad = 10.0;  // the turn is not bounded here (the odometry bounds it)
  w.Start(0.0, tilt * Position(0.0), 0.0);
  const double dt = 0.005;
  int samples = 0;
  LevelSample s;
  for (int k = 1; k <= 1400; ++k) {
    const double t = k * dt;
    const double tm = t - 0.5 * dt;  // the interval's midpoint: the midpoint rule
    const Eigen::Vector3d f =
        Attitude(tm).transpose() * (Acceleration(tm) + Eigen::Vector3d(0, 0, kG));
    w.Add(t, dt, tilt * Attitude(tm), f);
    if (k % 20 == 0 && w.Finish(t, tilt * Position(t), 0.3 * t, c, &s)) {
      ++samples;
      if (samples == 1) {
        EXPECT_NEAR(t, 5.0, 1e-9);
        // Second order in e: g |e|^2 ~ 2.5e-4 m/s^2 horizontal at most, 2.5e-5 rad.
        EXPECT_NEAR(s.z.x(), -e.y(), 3e-5);
        EXPECT_NEAR(s.z.y(), e.x(), 3e-5);
        EXPECT_NEAR(s.duration_s, 5.0, 1e-9);
        // Noise: 60 ug/sqrt(Hz) over int K^2 dt = T / 3, 5 mm at the three times (1/h^2 + 4/h^2
        // + 1/h^2 with h = 2.5 s), over g T / 2.
        const double expected_r =
            (std::pow(60e-6 * kG, 2) * 5.0 / 3.0 + 0.005 * 0.005 * 6.0 / 6.25) /
            std::pow(kG * 2.5, 2);
        EXPECT_NEAR(s.r, expected_r, 1e-15);
        // The mean attitude: a turn of 1.5 rad averaged, shorter than a rotation.
        EXPECT_LT(s.R_mean(0, 0), 0.8);
      }
    }
  }
  // One window by 7 s: the next started at 5 s and has not reached its end.
  EXPECT_EQ(samples, 1);
  EXPECT_TRUE(w.started());
}

TEST(LevelWindow, AWindowThatTurnsOrHasAPositionNotFiniteGivesNothing) {
  LevelWindowConfig c;
  c.window_s = 1.0;
  c.max_turn_rad = 0.1;
  LevelWindow w;
  LevelSample s;
  const auto still = [&](double t0, double t1, double heading) {
    for (double t = t0 + 0.01; t < t1 + 1e-9; t += 0.01) {
      w.Add(t, 0.01, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, kG));
    }
    return w.Finish(t1, Eigen::Vector3d::Zero(), heading, c, &s);
  };
  // Not started: the first Finish starts it; then a still window reads level.
  EXPECT_FALSE(w.Finish(0.0, Eigen::Vector3d::Zero(), 0.0, c, &s));
  EXPECT_FALSE(still(0.0, 0.5, 0.0));  // the middle
  EXPECT_TRUE(still(0.5, 1.0, 0.0));
  EXPECT_LT(s.z.norm(), 1e-12);
  // A window whose heading turns past the bound restarts at the turn.
  EXPECT_FALSE(still(1.0, 1.5, 0.05));
  EXPECT_FALSE(still(1.5, 2.0, 0.2));  // restarted: no sample
  EXPECT_FALSE(still(2.0, 2.5, 0.2));  // the new window's middle
  EXPECT_TRUE(still(2.5, 3.0, 0.25));
  // A position that is not finite restarts it too.
  EXPECT_FALSE(still(3.0, 3.5, 0.25));
  EXPECT_FALSE(w.Finish(4.0, Eigen::Vector3d::Constant(std::nan("")), 0.25, c, &s));
  EXPECT_FALSE(still(4.0, 4.5, 0.25));  // the middle again
}

}  // namespace
}  // namespace fusion
