// Tests the sensors' clocks and mounts in the Simulator (sim/simulator.h): clock offsets shift the
// IMU and LiDAR stamps exactly and nothing else, jitter stays within 3 sigma and keeps the stamps
// increasing, GNSS fixes are published latency_s after their measurement (stamped at reception
// or measurement, truth on the true clock, still in publication order), and the LiDAR is mounted
// with the configured extrinsic error.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/units.h"
#include "sim/simulator.h"
#include "worlds/generate.h"

using glio::units::kPi;

namespace sim {
namespace {

worlds::World ClockWorld() {
  worlds::WorldConfig config;
  config.rows = 3;
  config.row_length_m = 10.0;
  config.headland_m = 4.0;
  return worlds::GenerateWorld(config, worlds::RouteConfig{}, 3);
}

SimSetup ClockSetup() {
  SimSetup setup;
  setup.duration_s = 0.8;
  setup.robot.standstill_s = 0.5;
  setup.lidar.preset = "vlp16";
  setup.seed = 42;
  return setup;
}

struct Stream {
  std::vector<fusion::ImuSample> imu;
  std::vector<fusion::PointCloud> clouds;
  std::vector<fusion::GnssFix> fixes;
  std::vector<double> fix_published_s;
  std::vector<GnssTruth> gnss_truth;
  std::vector<double> truth_t_s;
};

Stream RunSim(const SimSetup& setup) {
  const SimModel model(ClockWorld(), setup);
  SimState state = MakeSimState(model);
  Stream out;
  double last_t = -1.0;
  while (auto m = Next(model, &state)) {
    EXPECT_GE(m->t_s, last_t);  // publication order
    last_t = m->t_s;
    if (const auto* s = sim::Get<fusion::ImuSample>(*m)) out.imu.push_back(*s);
    if (const auto* c = sim::Get<fusion::PointCloud>(*m)) out.clouds.push_back(*c);
    if (const auto* f = sim::Get<fusion::GnssFix>(*m)) {
      out.fixes.push_back(*f);
      out.fix_published_s.push_back(m->t_s);
    }
    if (const auto* g = sim::Get<GnssTruth>(*m)) out.gnss_truth.push_back(*g);
    if (const auto* t = sim::Get<TruthSample>(*m)) out.truth_t_s.push_back(t->t_s);
  }
  return out;
}

TEST(SimulatorClockTest, OffsetsShiftTheStampsExactlyAndNothingElse) {
  const Stream base = RunSim(ClockSetup());
  SimSetup setup = ClockSetup();
  setup.imu.clock_offset_s = 0.0123;
  setup.lidar.clock_offset_s = -0.0456;
  const Stream shifted = RunSim(setup);
  ASSERT_EQ(base.imu.size(), shifted.imu.size());
  for (std::size_t i = 0; i < base.imu.size(); ++i) {
    ASSERT_EQ(shifted.imu[i].t_s, base.imu[i].t_s + 0.0123) << "sample " << i;
    ASSERT_EQ(shifted.imu[i].accel_mps2, base.imu[i].accel_mps2) << "sample " << i;
    ASSERT_EQ(shifted.imu[i].gyro_radps, base.imu[i].gyro_radps) << "sample " << i;
  }
  ASSERT_EQ(base.clouds.size(), shifted.clouds.size());
  for (std::size_t i = 0; i < base.clouds.size(); ++i) {
    ASSERT_EQ(shifted.clouds[i].t_start_s, base.clouds[i].t_start_s - 0.0456) << "sweep " << i;
    ASSERT_EQ(shifted.clouds[i].points_lidar, base.clouds[i].points_lidar) << "sweep " << i;
    ASSERT_EQ(shifted.clouds[i].time_offset_s, base.clouds[i].time_offset_s) << "sweep " << i;
  }
  EXPECT_EQ(shifted.truth_t_s, base.truth_t_s);  // truth stays on the true clock
}

TEST(SimulatorClockTest, JitterStaysWithinThreeSigmaAndStampsIncrease) {
  SimSetup setup = ClockSetup();
  setup.imu.clock_offset_s = 0.002;
  setup.imu.clock_jitter_s = 0.0005;
  setup.lidar.clock_jitter_s = 0.001;
  const Stream base = RunSim(ClockSetup());
  const Stream jittered = RunSim(setup);
  ASSERT_EQ(base.imu.size(), jittered.imu.size());
  double sum = 0.0, sum2 = 0.0;
  for (std::size_t i = 0; i < base.imu.size(); ++i) {
    const double e = jittered.imu[i].t_s - base.imu[i].t_s - 0.002;
    ASSERT_LE(std::abs(e), 3.0 * 0.0005 + 1e-12) << "sample " << i;
    if (i > 0) {
      ASSERT_GT(jittered.imu[i].t_s, jittered.imu[i - 1].t_s) << "sample " << i;
    }
    ASSERT_EQ(jittered.imu[i].gyro_radps, base.imu[i].gyro_radps);
    sum += e;
    sum2 += e * e;
  }
  const double n = static_cast<double>(base.imu.size());
  EXPECT_NEAR(sum / n, 0.0, 0.0001);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.0005, 0.0001);
  for (std::size_t i = 0; i < base.clouds.size(); ++i) {
    EXPECT_LE(std::abs(jittered.clouds[i].t_start_s - base.clouds[i].t_start_s), 0.003 + 1e-12);
  }
  SimSetup bad = ClockSetup();
  bad.imu.clock_jitter_s = 0.001;  // 3 sigma = 3 ms > half of the 5 ms period
  EXPECT_FALSE(Validate(bad.imu).empty());
  EXPECT_TRUE(Validate(setup.imu).empty());
}

TEST(SimulatorClockTest, GnssFixesArePublishedLatencyLaterWithTheirStampRule) {
  SimSetup no_lidar = ClockSetup();
  no_lidar.lidar_enabled = false;
  const Stream base = RunSim(no_lidar);
  for (GnssStamp rule : {GnssStamp::kReception, GnssStamp::kMeasurement}) {
    SimSetup setup = no_lidar;
    setup.gnss.latency_s = 0.25;
    setup.gnss.latency_stamp = rule;
    const Stream late = RunSim(setup);
    // Measured at 0 .. 0.8 s; those published after the end of the run are not delivered.
    ASSERT_EQ(late.fixes.size(), base.fixes.size() - 3);
    ASSERT_EQ(late.gnss_truth.size(), late.fixes.size());
    for (std::size_t i = 0; i < late.fixes.size(); ++i) {
      const double measured_s = base.gnss_truth[i].t_s;
      EXPECT_EQ(late.gnss_truth[i].t_s, measured_s);  // truth: the true measurement time
      EXPECT_EQ(late.fix_published_s[i], measured_s + 0.25);
      EXPECT_EQ(late.fixes[i].t_s, rule == GnssStamp::kReception ? measured_s + 0.25 : measured_s);
      EXPECT_EQ(late.gnss_truth[i].fix_stamp_s, late.fixes[i].t_s);
      EXPECT_EQ(late.fixes[i].lat_deg, base.fixes[i].lat_deg);  // the same measurement
      EXPECT_EQ(late.gnss_truth[i].antenna_world_m, base.gnss_truth[i].antenna_world_m);
    }
  }
}

TEST(SimulatorClockTest, LidarIsMountedWithTheExtrinsicError) {
  SimSetup setup = ClockSetup();
  setup.lidar.extrinsic_error.yaw_deg = 1.0;
  setup.lidar.extrinsic_error.pitch_deg = -0.5;
  setup.lidar.extrinsic_error.x_m = 0.03;
  const Eigen::Isometry3d T_true = TrueBodyLidar(setup);
  const Eigen::Isometry3d T_nominal_true = setup.extrinsics.T_body_lidar.inverse() * T_true;
  const double angle_rad = Eigen::AngleAxisd(T_nominal_true.linear()).angle();
  // Yaw 1 deg then pitch -0.5 deg compose to acos((tr R - 1) / 2).
  const Eigen::Matrix3d R = fusion::RotationFromRpy(0.0, -0.5 * kPi / 180.0, kPi / 180.0);
  EXPECT_NEAR(angle_rad, std::acos((R.trace() - 1.0) / 2.0), 1e-12);
  EXPECT_NEAR(angle_rad * 180.0 / kPi, 1.118, 0.001);
  EXPECT_LT((T_nominal_true.translation() - Eigen::Vector3d(0.03, 0, 0)).norm(), 1e-12);
  // Without an error the mount is the nominal one, exactly.
  const SimSetup nominal = ClockSetup();
  EXPECT_TRUE(TrueBodyLidar(nominal).matrix() == nominal.extrinsics.T_body_lidar.matrix());
  // The simulated sweep sees the world from the true mount: it differs from the nominal one.
  const Stream a = RunSim(nominal);
  const Stream b = RunSim(setup);
  ASSERT_FALSE(a.clouds.empty());
  EXPECT_NE(a.clouds.front().points_lidar, b.clouds.front().points_lidar);
}

}  // namespace
}  // namespace sim
