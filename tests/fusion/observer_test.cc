// Tests fusion/observer (Eq. 13): convergence from a large initial error with exact measurements
// on an analytic trajectory, and the hierarchy (attitude unaffected by translation errors).
#include "fusion/observer.h"

#include <gtest/gtest.h>

#include "tests/fusion/synthetic.h"

namespace fusion {
namespace {

testing::Trajectory Circle() {
  return [](double t) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(4.0 * std::cos(0.25 * t), 4.0 * std::sin(0.25 * t), 0.5);
    T.linear() = (Eigen::AngleAxisd(0.25 * t + glio::units::kPi / 2, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(0.05 * std::sin(t), Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    return T;
  };
}

// IMU propagation at 200 Hz with observer updates from `measure(t)` at 10 Hz.
template <class Measure>
std::vector<ObserverState> RunObserver(ObserverState x, double duration, Measure measure) {
  const Extrinsics ex;
  const ObserverGains gains;
  const testing::Trajectory traj = Circle();
  const double dt = 0.005;
  const Eigen::Vector3d g(0, 0, -testing::kGravity);
  std::vector<ObserverState> history;
  auto body = [&](double t, const Eigen::Vector3d& prev_w, double prev_t) {
    const ImuSample s = testing::ImuAt(traj, t, ex);
    const Eigen::Vector3d w = ex.T_body_imu.linear() * s.gyro_radps - x.gyro_bias_radps;
    const Eigen::Vector3d alpha =
        prev_t < t ? Eigen::Vector3d((w - prev_w) / (t - prev_t)) : Eigen::Vector3d::Zero();
    return ImuToBody(s, ex.T_body_imu, x.gyro_bias_radps, x.accel_bias_mps2, alpha);
  };
  BodyImu prev = body(0.0, Eigen::Vector3d::Zero(), 0.0);
  const int n = static_cast<int>(duration / dt);
  for (int i = 1; i <= n; ++i) {
    const double t = i * dt;
    const BodyImu b = body(t, prev.omega_body_radps, prev.t_s);
    x.nav = Evaluate(MakeSegment(x.nav, prev, b, g), dt);
    prev = b;
    if (i % 20 == 0) {
      ObserverUpdate(gains, measure(t), 0.1, &x);
      history.push_back(x);
    }
  }
  return history;
}

ObserverState TrueStart() {
  const testing::Trajectory traj = Circle();
  ObserverState x;
  x.nav.p_world_body = traj(0).translation();
  x.nav.q_world_body = Eigen::Quaterniond(traj(0).linear());
  x.nav.v_world_body = (traj(1e-4).translation() - traj(-1e-4).translation()) / 2e-4;
  return x;
}

TEST(Observer, ConvergesFromLargeInitialError) {
  const testing::Trajectory traj = Circle();
  ObserverState x = TrueStart();
  x.nav.p_world_body += Eigen::Vector3d(1.2, -1.6, 0.0);  // 2 m
  x.nav.q_world_body = x.nav.q_world_body *
                       Eigen::Quaterniond(Eigen::AngleAxisd(30.0 * glio::units::kPi / 180,
                                                            Eigen::Vector3d(1, 2, 3).normalized()));
  const auto h = RunObserver(x, 60.0, [&](double t) { return traj(t); });
  const ObserverState& end = h.back();
  const Eigen::Isometry3d truth = traj(60.0);
  EXPECT_LT((end.nav.p_world_body - truth.translation()).norm(), 0.01);
  EXPECT_LT(Eigen::AngleAxisd(truth.linear().transpose() * end.nav.q_world_body.toRotationMatrix())
                .angle(),
            0.1 * glio::units::kPi / 180);
  EXPECT_LT(end.gyro_bias_radps.norm(), 1e-3);
  // The error decreases overall: after 5 s it is already below 10 % of the initial 2 m.
  EXPECT_LT((h[50].nav.p_world_body - traj(5.0).translation()).norm(), 0.2);
}

TEST(Observer, AttitudeBranchIgnoresTranslationErrors) {
  const testing::Trajectory traj = Circle();
  ObserverState x = TrueStart();
  x.nav.q_world_body =
      x.nav.q_world_body * Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()));
  const auto exact = RunObserver(x, 5.0, [&](double t) { return traj(t); });
  const auto shifted = RunObserver(x, 5.0, [&](double t) {
    Eigen::Isometry3d T = traj(t);
    T.translation() += Eigen::Vector3d(1.0, -0.5, 0.3);
    return T;
  });
  ASSERT_EQ(exact.size(), shifted.size());
  for (std::size_t i = 0; i < exact.size(); ++i) {
    ASSERT_LT(exact[i].nav.q_world_body.angularDistance(shifted[i].nav.q_world_body), 1e-12) << i;
    ASSERT_LT((exact[i].gyro_bias_radps - shifted[i].gyro_bias_radps).norm(), 1e-12) << i;
  }
  // ... while the translation branch does follow the shifted measurements.
  EXPECT_GT((exact.back().nav.p_world_body - shifted.back().nav.p_world_body).norm(), 0.5);
}

}  // namespace
}  // namespace fusion
