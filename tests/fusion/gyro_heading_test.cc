// Tests fusion/gyro_heading: the gyro-only heading of a turning, tilted body, unwrapped past
// 180 degrees, between samples and past the last one.
#include "fusion/gyro_heading.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/units.h"

namespace fusion {
namespace {

using glio::units::kDegToRad;

TEST(GyroHeading, IntegratesATurnUnwrappedBetweenAndPastSamples) {
  // A body rolled 5 deg and pitched -3 deg (a levelled start on a side slope) turning about W's
  // vertical at a rate that ramps from 0 to 30 deg/s over 2 s and holds, sampled at 200 Hz: its
  // body rate is R^T w_z. The heading is the integral of the vertical rate.
  const Eigen::Quaterniond tilt(Eigen::AngleAxisd(5.0 * kDegToRad, Eigen::Vector3d::UnitX()) *
                                Eigen::AngleAxisd(-3.0 * kDegToRad, Eigen::Vector3d::UnitY()));
  const auto rate = [](double t) { return 30.0 * kDegToRad * std::min(1.0, t / 2.0); };
  const auto heading = [](double t) {  // integral of the rate
    const double w = 30.0 * kDegToRad;
    return t <= 2.0 ? w * t * t / 4.0 : w * (1.0 + (t - 2.0));
  };
  GyroHeading g;
  EXPECT_FALSE(g.started());
  g.Start(0.0, tilt);
  EXPECT_TRUE(g.started());
  const double dt = 0.005;
  for (int k = 1; k <= 1600; ++k) {  // 8 s: 210 deg, past +180
    const double t = k * dt;
    const Eigen::Quaterniond q =
        Eigen::AngleAxisd(heading(t), Eigen::Vector3d::UnitZ()) * tilt;  // W <- body
    g.Add(t, q.conjugate() * Eigen::Vector3d(0.0, 0.0, rate(t)));
    // The trapezoid of the ramp is exact; holding the previous rate would lag by rate dt / 2.
    if (k == 200) {
      EXPECT_NEAR(g.YawAt(t), heading(t), 1e-6);
    }
  }
  // Past the ramp the rate is constant: exact too.
  EXPECT_NEAR(g.YawAt(8.0), heading(8.0), 1e-6);
  EXPECT_GT(g.YawAt(8.0), glio::units::kPi);  // unwrapped
  // Between two samples, and 2.5 ms past the last one (a sweep end the IMU has not reached).
  EXPECT_NEAR(g.YawAt(7.9975), heading(7.9975), 1e-6);
  EXPECT_NEAR(g.YawAt(8.0025), heading(8.0025), 1e-6);
}

TEST(GyroHeading, IgnoresSamplesOutOfOrderOrNotFinite) {
  GyroHeading g;
  g.Start(0.0, Eigen::Quaterniond::Identity());
  const Eigen::Vector3d w(0.0, 0.0, 0.1);
  g.Add(0.01, w);
  g.Add(0.02, w);
  const double before = g.YawAt(0.02);
  g.Add(0.015, Eigen::Vector3d(0.0, 0.0, 100.0));        // out of order
  g.Add(0.03, Eigen::Vector3d(0.0, 0.0, std::nan("")));  // not finite
  EXPECT_DOUBLE_EQ(g.YawAt(0.02), before);
  g.Add(0.03, w);
  EXPECT_NEAR(g.YawAt(0.03), 0.1 * 0.02 + 0.05 * 0.01, 1e-12);  // the first interval from 0 rad/s
}

}  // namespace
}  // namespace fusion
