// Tests fusion/imu: Eq. (6) propagation of an analytic helix within its derived error bound, the
// lever-arm conversion, and the static calibration (biases, roll/pitch).
#include "fusion/imu.h"

#include <gtest/gtest.h>

#include "tests/fusion/synthetic.h"

namespace fusion {
namespace {

using testing::kGravity;

// Helix of radius R about z, yaw rate w, climb c: the body's x axis along the tangent.
testing::Trajectory Helix(double R, double w, double c) {
  return [=](double t) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(R * std::cos(w * t), R * std::sin(w * t), c * t);
    T.linear() = Eigen::AngleAxisd(w * t + glio::units::kPi / 2, Eigen::Vector3d::UnitZ())
                     .toRotationMatrix();
    return T;
  };
}

TEST(Imu, HelixPropagationWithinDerivedBound) {
  const double R = 5.0, w = 0.5, c = 0.2, dt = 0.005, T = 10.0;
  const Extrinsics ex;  // Table 1: IMU 0.68 m off the body origin, flipped (lever arm exercised)
  const testing::Trajectory traj = Helix(R, w, c);
  // Exact initial state.
  NavState x;
  x.t_s = 0.0;
  x.p_world_body = traj(0.0).translation();
  x.q_world_body = Eigen::Quaterniond(traj(0.0).linear());
  x.v_world_body = Eigen::Vector3d(0.0, R * w, c);
  const Eigen::Vector3d g(0, 0, -kGravity);
  BodyImu prev = ImuToBody(testing::ImuAt(traj, 0.0, ex), ex.T_body_imu, Eigen::Vector3d::Zero(),
                           Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const int n = static_cast<int>(T / dt);
  for (int i = 1; i <= n; ++i) {
    const BodyImu b = ImuToBody(testing::ImuAt(traj, i * dt, ex), ex.T_body_imu,
                                Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                Eigen::Vector3d::Zero());  // constant rate: alpha = 0
    const ImuSegment seg = MakeSegment(x, prev, b, g);
    x = Evaluate(seg, dt);
    prev = b;
  }
  // Bound: the world acceleration a(t) = -R w^2 (cos, sin, 0) is replaced by its linear
  // interpolation between samples (the jerk term), whose error is <= |a''| dt^2 / 8 = R w^4 dt^2/8;
  // integrated twice over T: |dp| <= T^2 / 2 * R w^4 dt^2 / 8 (rotation is exact: constant rate).
  // The sampled derivatives add ~1e-7 m/s^2; we allow 4x plus 1e-5 m for them.
  const double bound = 0.5 * T * T * R * std::pow(w, 4) * dt * dt / 8.0;
  const Eigen::Isometry3d truth = traj(T);
  const double err = (x.p_world_body - truth.translation()).norm();
  EXPECT_LT(err, 4.0 * bound + 1e-5) << "bound " << bound;
  const double rot_err =
      Eigen::AngleAxisd(truth.linear().transpose() * x.q_world_body.toRotationMatrix()).angle();
  EXPECT_LT(rot_err, 1e-6);
  // A first-order (Euler) integrator would be off by ~R w^2 T dt / 2 = 0.03 m: well outside.
  EXPECT_LT(4.0 * bound + 1e-5, 0.5 * R * w * w * T * dt / 2.0);
}

TEST(Imu, LeverArmRemovesCentripetalTerm) {
  // Spinning in place at 1 rad/s about z: the body origin does not accelerate, the IMU (0.28 m
  // ahead) feels w^2 r toward the axis; at the body origin only gravity remains.
  const Extrinsics ex;
  const testing::Trajectory spin = [](double t) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return T;
  };
  const ImuSample s = testing::ImuAt(spin, 1.0, ex);
  const BodyImu b = ImuToBody(s, ex.T_body_imu, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                              Eigen::Vector3d::Zero());
  EXPECT_NEAR(b.accel_body_mps2.x(), 0.0, 1e-5);
  EXPECT_NEAR(b.accel_body_mps2.y(), 0.0, 1e-5);
  EXPECT_NEAR(b.accel_body_mps2.z(), kGravity, 1e-5);
  EXPECT_NEAR(b.omega_body_radps.z(), 1.0, 1e-6);
  // Without the lever-arm term the reading is off by w^2 |r_xy| = 0.28 m/s^2.
  EXPECT_NEAR((ex.T_body_imu.linear() * s.accel_mps2 - b.accel_body_mps2).norm(), 0.28, 1e-4);
}

TEST(Imu, StaticCalibrationRecoversBiasesAndTilt) {
  const Extrinsics ex;
  const double roll = 0.03, pitch = -0.02;
  const testing::Trajectory still = [=](double) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = RotationFromRpy(roll, pitch, 0.0);
    return T;
  };
  // Biases injected in the IMU frame; the accelerometer bias along the IMU's z (gravity).
  const Eigen::Vector3d gyro_bias(0.01, -0.02, 0.005);
  const Eigen::Vector3d accel_bias(0.0, 0.0, 0.15);
  worlds::Rng rng(7);
  std::vector<ImuSample> samples;
  for (int i = 0; i < 600; ++i) {
    ImuSample s = testing::ImuAt(still, i * 0.005, ex, accel_bias, gyro_bias);
    s.gyro_radps += Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()) * 1e-3;
    s.accel_mps2 += Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()) * 1e-2;
    samples.push_back(s);
  }
  const ImuCalibration c = CalibrateStatic(samples, ex.T_body_imu.linear(), kGravity);
  const Eigen::Matrix3d R = ex.T_body_imu.linear();
  EXPECT_LT((c.gyro_bias_radps - R * gyro_bias).norm(), 2e-4);
  // Along gravity the accelerometer bias is observable (DLIO): |mean| - g.
  const Eigen::Vector3d up_body = still(0).linear().transpose() * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(c.accel_bias_mps2.dot(up_body), (R * accel_bias).dot(up_body), 3e-3);
  const Eigen::Vector3d up_est = c.q_world_body.conjugate() * Eigen::Vector3d::UnitZ();
  EXPECT_LT(std::acos(std::min(1.0, up_est.dot(up_body))), 1e-3);
  // Yaw of the initial attitude is zero by definition of W.
  const Eigen::Vector3d x_w = c.q_world_body * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(x_w.y(), x_w.x()), 0.0, 1e-9);
}

}  // namespace
}  // namespace fusion
