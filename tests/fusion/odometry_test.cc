// Tests fusion/odometry end to end on synthetic orchard sequences: glio accuracy with exact IMU +
// GNSS, lo against a constant-velocity truth, lio ignoring GNSS, determinism, and faults counted
// with the state bounded.
#include "fusion/odometry.h"

#include <gtest/gtest.h>

#include "tests/fusion/synthetic.h"

namespace fusion {
namespace {

constexpr double kLat0 = 34.25, kLon0 = 108.07, kAlt0 = 450.0;

struct Sequence {
  testing::Scene scene = testing::MakeOrchard(4, 3.5, 1.2, -10, 40, true, 21);
  testing::Trajectory traj = testing::DriveTrajectory(3.0, 1.0, 0.0, 0.3);
  Extrinsics ex;
  testing::LidarModel lidar;
  Sequence() { lidar.columns = 450; }
};

// Translation RMSE of the scan poses against the truth (W = truth body frame at t = 0).
double Ate(const Odometry& odo, const testing::Trajectory& traj) {
  const Eigen::Isometry3d T0 = traj(0.0);
  double sum = 0.0;
  for (const StampedPose& p : odo.ScanPoses()) {
    sum += ((T0 * p.T_world_body).translation() - traj(p.t_s).translation()).squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(std::max<std::size_t>(1, odo.ScanPoses().size())));
}

auto ExactGnss(const Sequence& s) {
  return [&s](double t) {
    return testing::GnssAt(s.traj, t, s.ex, kLat0, kLon0, kAlt0, 0.5, GnssStatus::kFixed, 12);
  };
}

TEST(Odometry, GlioDrivesThroughOrchardWithinFewCentimetres) {
  Sequence s;
  Odometry odo(Config{}, s.ex);
  testing::RunSequence(&odo, s.scene, s.traj, s.ex, s.lidar, 23.0, 200.0, 10.0, ExactGnss(s));
  Config lio_config;
  lio_config.mode = Mode::kLio;
  Odometry lio(lio_config, s.ex);
  testing::RunSequence(&lio, s.scene, s.traj, s.ex, s.lidar, 23.0, 200.0, 10.0, ExactGnss(s));
  ASSERT_GT(odo.ScanPoses().size(), 150u);
  // GNSS never hurts. (Over these 20 m the odometry drifts 7 cm, mostly in height, while a fixed
  // solution may carry a 2 cm bias, 4 cm vertically: the filter cannot yet tell the two apart;
  // the GnssFilter tests show the correction of longer drifts.)
  EXPECT_LT(Ate(odo, s.traj), 0.06);
  EXPECT_LE(Ate(odo, s.traj), 1.05 * Ate(lio, s.traj));
  const Eigen::Isometry3d T0 = s.traj(0.0);
  const StampedPose& last = odo.ScanPoses().back();
  EXPECT_LT(((T0 * last.T_world_body).translation() - s.traj(last.t_s).translation()).norm(), 0.15);
  EXPECT_TRUE(odo.state().gnss_yaw_known);
  // T_W_G: the truth world is ENU rotated by -0.5 rad.
  EXPECT_NEAR(Eigen::AngleAxisd(odo.state().T_world_enu.linear()).angle(), 0.5, 0.01);
  EXPECT_GT(odo.GnssCounts().used, 100);
  EXPECT_EQ(odo.GnssCounts().rejected_health, 0);
  EXPECT_GE(odo.Keyframes().keyframes().size(), 3u);
  const ScanRecord& r = odo.LastRecord();
  EXPECT_GT(r.correspondences, 100);
  EXPECT_GT(r.tau_m, 0.0);
  EXPECT_LE(r.icp_iterations, Config{}.icp.max_iterations);
}

// Mode gnss: the IMU-propagated fixes, no LiDAR. With exact fixes it follows them (the error is
// the heading of the T_W_G track dead-reckoned over the first metres); without fixes it has only
// the IMU (exact in this synthetic data) and uses no fix.
TEST(Odometry, GnssModeFollowsTheFixesAndReadsNoLidar) {
  Sequence s;
  Config c;
  c.mode = Mode::kGnss;
  Odometry odo(c, s.ex);
  testing::RunSequence(&odo, s.scene, s.traj, s.ex, s.lidar, 23.0, 200.0, 10.0, ExactGnss(s));
  ASSERT_GT(odo.ScanPoses().size(), 150u);
  EXPECT_LT(Ate(odo, s.traj), 0.06);
  EXPECT_GT(odo.GnssCounts().used, 100);
  EXPECT_EQ(odo.LastRecord().correspondences, 0);
  EXPECT_EQ(odo.LocalMap().NumVoxels(), 0u);
  EXPECT_TRUE(odo.state().gnss_yaw_known);
  Odometry blind(c, s.ex);
  testing::RunSequence(&blind, s.scene, s.traj, s.ex, s.lidar, 23.0, 200.0, 0.0, ExactGnss(s));
  EXPECT_EQ(blind.GnssCounts().used, 0);
  EXPECT_FALSE(blind.state().gnss_yaw_known);
}

TEST(Odometry, LioIgnoresGnssAndIsDeterministic) {
  Sequence s;
  Config c = Config{};
  c.mode = Mode::kLio;
  Odometry with(c, s.ex), without(c, s.ex);
  testing::RunSequence(&with, s.scene, s.traj, s.ex, s.lidar, 10.0, 200.0, 10.0, ExactGnss(s));
  testing::RunSequence(&without, s.scene, s.traj, s.ex, s.lidar, 10.0, 200.0, 0.0, ExactGnss(s));
  EXPECT_EQ(with.GnssCounts().received, 0);
  EXPECT_EQ(with.GnssCounts().used, 0);
  ASSERT_EQ(with.ScanPoses().size(), without.ScanPoses().size());
  for (std::size_t i = 0; i < with.ScanPoses().size(); ++i) {
    ASSERT_TRUE(with.ScanPoses()[i].T_world_body.matrix() ==
                without.ScanPoses()[i].T_world_body.matrix())
        << "scan " << i;
  }
  EXPECT_LT(Ate(with, s.traj), 0.05);
  EXPECT_EQ(with.Faults().imu_inconsistent, 0);  // a healthy IMU never trips the check
}

// Forwards to an Odometry, adding `accel_mps2` along body x to the IMU samples in [t0, t1).
struct SpikedImu {
  Odometry* odo;
  double t0, t1, accel_mps2;
  void AddImu(ImuSample s) {
    if (s.t_s >= t0 && s.t_s < t1) s.accel_mps2.x() += accel_mps2;
    odo->AddImu(s);
  }
  void AddGnss(const GnssFix& f) { odo->AddGnss(f); }
  void AddScan(const PointCloud& c) { odo->AddScan(c); }
};

double MaxErrorAfter(const Odometry& odo, const testing::Trajectory& traj, double t0) {
  const Eigen::Isometry3d T0 = traj(0.0);
  double e = 0.0;
  for (const StampedPose& p : odo.ScanPoses()) {
    if (p.t_s < t0) continue;
    e = std::max(e, ((T0 * p.T_world_body).translation() - traj(p.t_s).translation()).norm());
  }
  return e;
}

// Mode gnss through an outage during which the accelerometer is off by 0.8 m/s^2: the IMU-only
// prediction ends metres away, every returning fix fails Eq. (5), and the mode restarts from
// the fixes instead of rejecting them for ever.
TEST(Odometry, GnssModeRestartsFromTheFixesAfterAnOutage) {
  Sequence s;
  Config c;
  c.mode = Mode::kGnss;
  Odometry odo(c, s.ex);
  SpikedImu imu{&odo, 10.0, 15.0, 0.8};
  auto gnss = [&s](double t) {
    GnssFix f = testing::GnssAt(s.traj, t, s.ex, kLat0, kLon0, kAlt0, 0.5, GnssStatus::kFixed, 12);
    if (t >= 9.0 && t < 16.0) f.status = GnssStatus::kNone;
    return f;
  };
  testing::RunSequence(&imu, s.scene, s.traj, s.ex, s.lidar, 23.0, 200.0, 10.0, gnss);
  EXPECT_GT(odo.Faults().gnss_jumps, 0);
  EXPECT_EQ(odo.GnssCounts().restarts, 1);
  // Without the restart it ends 30 m off; what remains is the T_W_G heading, dead-reckoned across
  // the outage along this winding lane (mode gnss has no odometry track).
  EXPECT_LT(MaxErrorAfter(odo, s.traj, 19.0), 1.5);
}

// A 5 g, 50 ms accelerometer spike (a shock, or a glitch of the part) says the vehicle gained
// 2.5 m/s in a sweep: the plausibility check holds the velocity over that sweep and the error
// stays at centimetres. Without the check the observer's velocity correction is too slow and
// lio ends far off.
TEST(Odometry, ImuSpikeIsDetectedAndTheVelocityReEstimated) {
  Sequence s;
  Config c = Config{};
  c.mode = Mode::kLio;
  Odometry checked(c, s.ex);
  SpikedImu a{&checked, 8.0, 8.05, 50.0};
  testing::RunSequence(&a, s.scene, s.traj, s.ex, s.lidar, 14.0, 200.0, 0.0, ExactGnss(s));
  EXPECT_GE(checked.Faults().imu_inconsistent, 1);
  EXPECT_LE(checked.Faults().imu_inconsistent, 5);
  EXPECT_LT(MaxErrorAfter(checked, s.traj, 8.0), 0.25);
  EXPECT_LT(MaxErrorAfter(checked, s.traj, 9.0), 0.1);  // recovered within a second

  c.imu.max_horizontal_accel_mps2 = 1000.0;  // check off
  Odometry unchecked(c, s.ex);
  SpikedImu b{&unchecked, 8.0, 8.05, 50.0};
  testing::RunSequence(&b, s.scene, s.traj, s.ex, s.lidar, 14.0, 200.0, 0.0, ExactGnss(s));
  EXPECT_EQ(unchecked.Faults().imu_inconsistent, 0);
  EXPECT_GT(MaxErrorAfter(unchecked, s.traj, 9.0), 0.5);
}

// Mode lo (KISS-ICP: constant-velocity prior, every scan in the local voxel map) on a 16-beam
// sweep sequence that stands still for two sweeps, then moves at constant velocity. With
// `ground` the flat floor is in the scene.
void RunLo(bool ground, Odometry* odo) {
  Sequence s;
  s.scene.ground = ground;
  s.traj = [](double t) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    const double m = std::max(0.0, t - 0.2);
    T.translation() = Eigen::Vector3d(-5.0 + 1.2 * m, 0.1 * m, 0.7);
    return T;
  };
  for (int k = 0; k < 40; ++k)
    odo->AddScan(testing::CastScan(s.scene, s.traj, s.ex, s.lidar, 0.1 * k));
}

Config LoConfig() {
  Config c;
  c.mode = Mode::kLo;
  return c;
}

// Largest error of the lo scan poses against the constant-velocity truth from scan 4 on (W is the
// body at the first scan's end; the truth moves at (1.2, 0.1, 0) m/s from t = 0.2 s).
double LoMaxError(const Odometry& odo) {
  const StampedPose& first = odo.ScanPoses().front();
  double worst = 0.0;
  for (std::size_t k = 4; k < odo.ScanPoses().size(); ++k) {
    const StampedPose& p = odo.ScanPoses()[k];
    const Eigen::Vector3d expected = Eigen::Vector3d(1.2, 0.1, 0.0) * (p.t_s - 0.2);
    const Eigen::Vector3d rel = first.T_world_body.inverse() * p.T_world_body.translation();
    worst = std::max(worst, (rel - expected).norm());
  }
  return worst;
}

TEST(Odometry, LoMatchesConstantVelocityMotion) {
  Odometry odo(LoConfig(), Extrinsics{});
  RunLo(false, &odo);
  ASSERT_EQ(odo.ScanPoses().size(), 40u);
  // The velocity step at t = 0.2 s is not in the constant-velocity prior: the first moving sweep
  // is deskewed and predicted with zero motion and leaves a few centimetres behind.
  EXPECT_LT(LoMaxError(odo), 0.06);
  // Mean velocity over the last 2 s (the per-scan velocity carries the registration's noise).
  const std::vector<StampedPose>& poses = odo.ScanPoses();
  const Eigen::Vector3d v =
      (poses[39].T_world_body.translation() - poses[19].T_world_body.translation()) /
      (poses[39].t_s - poses[19].t_s);
  EXPECT_LT(
      (poses[0].T_world_body.linear().transpose() * v - Eigen::Vector3d(1.2, 0.1, 0.0)).norm(),
      0.02);
  EXPECT_LT(odo.state().v_world_body_mps.norm(), 1.5);
}

// The same sequence over flat ground. After the standstill the local map holds the ground as the
// concentric rings of one sensor pose; with the paper's pure point-to-point residual each moving
// ground point matches the same ring radially and the sweep is pulled back toward the standstill
// (the estimate stayed at the start, 4.5 m behind after 4 s; PRBonn/kiss-icp issue 17). The ground
// residuals (fusion/registration.h) leave the along-ground position to the trees.
TEST(Odometry, LoMatchesConstantVelocityMotionOnFlatGround) {
  Odometry odo(LoConfig(), Extrinsics{});
  RunLo(true, &odo);
  ASSERT_EQ(odo.ScanPoses().size(), 40u);
  EXPECT_LT(LoMaxError(odo), 0.06);
}

TEST(Odometry, FaultsAreCountedAndStateStaysBounded) {
  Sequence s;
  Odometry odo(Config{}, s.ex);
  const double imu_dt = 0.005;
  double next_scan = 3.05, next_gnss = 0.05;
  int scan_index = 0;
  for (long i = 1; i <= static_cast<long>(13.0 / imu_dt); ++i) {
    const double t = static_cast<double>(i) * imu_dt;
    if (t > 7.0 && t < 7.3) continue;  // IMU gap of 0.3 s
    odo.AddImu(testing::ImuAt(s.traj, t, s.ex));
    if (i == 1500) odo.AddImu(testing::ImuAt(s.traj, t - 0.5, s.ex));  // out of order
    while (next_gnss <= t) {
      GnssFix f = testing::GnssAt(s.traj, next_gnss, s.ex, kLat0, kLon0, kAlt0, 0.0,
                                  GnssStatus::kFixed, 12);
      if (next_gnss > 11.0 && next_gnss < 11.3) {
        f = testing::GnssAt(s.traj, next_gnss, s.ex, kLat0, kLon0, kAlt0, 0.0, GnssStatus::kFixed,
                            12, Eigen::Vector3d(0.0, 6.0, 0.0));  // jump
      }
      if (next_gnss > 10.0 && next_gnss < 10.2) f.num_sats = 3;
      odo.AddGnss(f);
      next_gnss += 0.1;
    }
    if (t >= next_scan + 0.1) {
      PointCloud c = testing::CastScan(s.scene, s.traj, s.ex, s.lidar, next_scan);
      if (scan_index == 40) c = PointCloud{next_scan, {}, {}, {}, {}};  // empty scan
      if (scan_index == 50) {
        for (std::size_t k = 0; k < c.size(); k += 7) c.points_lidar[k].x() = std::nanf("");
        c.points_lidar[1].y() = std::numeric_limits<float>::infinity();
      }
      if (scan_index < 60 || scan_index >= 63) odo.AddScan(c);  // 3 sweeps lost
      ++scan_index;
      next_scan += 0.1;
    }
  }
  odo.Flush();
  const FaultCounters& f = odo.Faults();
  EXPECT_EQ(f.empty_scans, 1);
  EXPECT_EQ(f.scans_with_nan, 1);
  EXPECT_GT(f.nan_points, 100);
  EXPECT_GE(f.imu_gaps, 1);
  EXPECT_EQ(f.out_of_order_imu, 1);
  EXPECT_EQ(f.lidar_gaps, 1);
  EXPECT_GE(f.gnss_jumps, 2);
  EXPECT_GE(odo.GnssCounts().rejected_few_satellites, 1);
  const Eigen::Isometry3d T0 = s.traj(0.0);
  for (const StampedPose& p : odo.ScanPoses()) {
    ASSERT_TRUE(p.T_world_body.matrix().allFinite());
    ASSERT_LT(((T0 * p.T_world_body).translation() - s.traj(p.t_s).translation()).norm(), 0.3)
        << "t " << p.t_s;
  }
  // Out-of-order scan: dropped and counted.
  odo.AddScan(testing::CastScan(s.scene, s.traj, s.ex, s.lidar, 1.0));
  EXPECT_EQ(odo.Faults().out_of_order_scans, 1);
}

// A scan whose end equals the IMU sample that finished the calibration (the state time) is in
// order: it is processed, not counted as out of order (it was, in every simulated run).
TEST(Odometry, ScanEndingAtTheStateTimeIsInOrder) {
  Sequence s;
  Odometry odo(Config{}, s.ex);
  double t_cal = 0.0;
  for (long i = 1; i <= 1000 && !odo.state().initialized; ++i) {
    t_cal = static_cast<double>(i) * 0.005;
    odo.AddImu(testing::ImuAt(s.traj, t_cal, s.ex));
  }
  ASSERT_TRUE(odo.state().initialized);
  PointCloud c = testing::CastScan(s.scene, s.traj, s.ex, s.lidar, t_cal - 0.1);
  // A sweep of the static period that ends just before t_cal but is handed over after the
  // sample that finished the calibration (the loop's order at equal publish times): before
  // initialisation, not out of order.
  const int before_init = odo.Faults().scans_before_init;
  odo.AddScan(c);
  EXPECT_EQ(odo.Faults().out_of_order_scans, 0);
  EXPECT_EQ(odo.Faults().scans_before_init, before_init + 1);
  c.t_start_s = t_cal;
  for (float& dt : c.time_offset_s) dt = 0.0f;  // every point fired at t_cal: the end is t_cal
  odo.AddScan(c);
  EXPECT_EQ(odo.Faults().out_of_order_scans, 0);
  ASSERT_EQ(odo.ScanPoses().size(), 1u);
  EXPECT_EQ(odo.ScanPoses().back().t_s, t_cal);
  // The same scan again is out of order (not after the previous scan).
  odo.AddScan(c);
  EXPECT_EQ(odo.Faults().out_of_order_scans, 1);
}

}  // namespace
}  // namespace fusion
