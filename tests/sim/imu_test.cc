// Tests the IMU model (sim/imu_model) and the MuJoCo IMU site: gravity in the IMU frame with the
// Table 1 mounting, Allan deviation of the white noise and of the bias random walk, presets.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/units.h"
#include "fusion/extrinsics.h"
#include "sim/imu_model.h"
#include "sim/physics.h"
#include "worlds/generate.h"

using glio::units::kPi;

namespace sim {
namespace {

// Overlapping Allan deviation of samples y (spacing dt_s) at tau = m * dt_s.
double AllanDeviation(const std::vector<double>& y, int m) {
  std::vector<double> cum(y.size() + 1, 0.0);
  for (std::size_t i = 0; i < y.size(); ++i) cum[i + 1] = cum[i] + y[i];
  const std::size_t n = y.size();
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t k = 0; k + 2 * static_cast<std::size_t>(m) <= n; ++k) {
    const double a1 = (cum[k + m] - cum[k]) / m;
    const double a2 = (cum[k + 2 * m] - cum[k + m]) / m;
    sum += (a2 - a1) * (a2 - a1);
    ++count;
  }
  return std::sqrt(0.5 * sum / static_cast<double>(count));
}

// Static record of one gyro and one accelerometer axis per axis index.
struct Record {
  std::vector<double> gyro[3], accel[3];
};

Record StaticRecord(const ImuNoiseParams& params,
                    double rate_hz,
                    double duration_s,
                    std::uint64_t seed) {
  Rng rng(seed);
  ImuState state = InitImuState(params, &rng);
  Record r;
  const double dt = 1.0 / rate_hz;
  const auto n = static_cast<std::size_t>(duration_s * rate_hz);
  for (std::size_t k = 0; k < n; ++k) {
    const fusion::ImuSample s =
        SampleImu(params, static_cast<double>(k) * dt, dt, Eigen::Vector3d::Zero(),
                  Eigen::Vector3d::Zero(), &state, &rng);
    for (int a = 0; a < 3; ++a) {
      r.gyro[a].push_back(s.gyro_radps[a]);
      r.accel[a].push_back(s.accel_mps2[a]);
    }
  }
  return r;
}

TEST(ImuTest, AllanDeviationAtOneSecondMatchesWhiteNoiseDensity) {
  ImuNoiseParams p = ResolveImuNoise(ImuConfig{});
  p.gyro_bias_random_walk_radps2_rthz = 0.0;
  p.accel_bias_random_walk_mps3_rthz = 0.0;
  p.gyro_turn_on_bias_radps = 0.0;
  p.accel_turn_on_bias_mps2 = 0.0;
  const double rate = 200.0;
  const Record r = StaticRecord(p, rate, 600.0, 11);
  for (int a = 0; a < 3; ++a) {
    // Allan deviation of white noise of density N at tau: N / sqrt(tau).
    EXPECT_NEAR(AllanDeviation(r.gyro[a], 200) / p.gyro_noise_density_radps_rthz, 1.0, 0.1)
        << "gyro axis " << a;
    EXPECT_NEAR(AllanDeviation(r.accel[a], 200) / p.accel_noise_density_mps2_rthz, 1.0, 0.1)
        << "accel axis " << a;
  }
  // And the -1/2 slope of white noise between 0.1 s and 1 s.
  const double slope = std::log10(AllanDeviation(r.gyro[0], 200) / AllanDeviation(r.gyro[0], 20));
  EXPECT_NEAR(slope, -0.5, 0.05);
}

TEST(ImuTest, BiasRandomWalkShowsHalfSlope) {
  ImuNoiseParams p = ResolveImuNoise(ImuConfig{});
  p.gyro_noise_density_radps_rthz = 0.0;
  p.accel_noise_density_mps2_rthz = 0.0;
  // A coarse rate is enough for the random walk (the model is continuous-time consistent).
  const double rate = 10.0;
  const Record r = StaticRecord(p, rate, 20000.0, 12);
  for (int a = 0; a < 3; ++a) {
    const double s10 = AllanDeviation(r.gyro[a], 100);    // tau = 10 s
    const double s100 = AllanDeviation(r.gyro[a], 1000);  // tau = 100 s
    EXPECT_NEAR(std::log10(s100 / s10), 0.5, 0.1) << "gyro axis " << a;
    // Rate random walk K: sigma(tau) = K sqrt(tau / 3).
    EXPECT_NEAR(s10 / (p.gyro_bias_random_walk_radps2_rthz * std::sqrt(10.0 / 3.0)), 1.0, 0.15)
        << "gyro axis " << a;
    const double a10 = AllanDeviation(r.accel[a], 100);
    const double a100 = AllanDeviation(r.accel[a], 1000);
    EXPECT_NEAR(std::log10(a100 / a10), 0.5, 0.1) << "accel axis " << a;
  }
}

TEST(ImuTest, PresetsAndOverrides) {
  const ImuNoiseParams mti630 = ResolveImuNoise(ImuConfig{});
  EXPECT_NEAR(mti630.gyro_noise_density_radps_rthz, 0.007 * kPi / 180.0, 1e-12);
  EXPECT_NEAR(mti630.accel_noise_density_mps2_rthz, 60e-6 * 9.80665, 1e-12);
  // 8 deg/h bias instability -> 0.664 * B * sqrt(3 / 100 s).
  EXPECT_NEAR(mti630.gyro_bias_random_walk_radps2_rthz,
              0.664 * 8.0 * kPi / 180.0 / 3600.0 * std::sqrt(0.03), 1e-12);
  ImuConfig low;
  low.preset = "mti_1";
  const ImuNoiseParams mti1 = ResolveImuNoise(low);
  EXPECT_NEAR(mti1.accel_noise_density_mps2_rthz, 2.0 * mti630.accel_noise_density_mps2_rthz,
              1e-12);
  EXPECT_GT(mti1.gyro_bias_random_walk_radps2_rthz, mti630.gyro_bias_random_walk_radps2_rthz);
  low.accel_noise_density_ug_rthz = 0.0;  // explicit override wins over the preset
  EXPECT_EQ(ResolveImuNoise(low).accel_noise_density_mps2_rthz, 0.0);
}

TEST(ImuTest, SaturatesAtRange) {
  ImuNoiseParams p;
  p.gyro_range_radps = 1.0;
  p.accel_range_mps2 = 20.0;
  Rng rng(3);
  ImuState state;
  const fusion::ImuSample s = SampleImu(p, 0.0, 0.005, Eigen::Vector3d(50.0, -50.0, 1.0),
                                        Eigen::Vector3d(3.0, -0.5, -2.0), &state, &rng);
  EXPECT_EQ(s.accel_mps2, Eigen::Vector3d(20.0, -20.0, 1.0));
  EXPECT_EQ(s.gyro_radps, Eigen::Vector3d(1.0, -0.5, -1.0));
}

TEST(ImuTest, AtRestReadsGravityInTheMountedImuFrame) {
  worlds::WorldConfig config;
  config.rows = 2;
  config.row_length_m = 8.0;
  config.terrain.amplitude_m = 0.0;
  const worlds::World world = worlds::GenerateWorld(config, worlds::RouteConfig{}, 5);
  const RobotConfig robot;
  const fusion::Extrinsics extrinsics;
  std::string error;
  PhysicsModel physics = BuildPhysicsModel(world, robot, extrinsics, &error);
  ASSERT_TRUE(physics.model) << error;
  MjDataPtr d = MakePhysicsData(physics);
  const double zero[4] = {0, 0, 0, 0};
  PhysicsSnapshot s;
  while (d->time < 1.0) s = StepPhysics(physics, zero, d.get());
  // Table 1 mounting: roll 180, yaw 180 -> IMU x backward, y left, z down. The accelerometer
  // measures the specific force, +g upward, so on level ground a_z = -9.81 and a_x, a_y ~ 0.
  EXPECT_NEAR(s.accel_imu_mps2.z(), -9.81, 0.05);
  EXPECT_NEAR(s.accel_imu_mps2.x(), 0.0, 0.05);
  EXPECT_NEAR(s.accel_imu_mps2.y(), 0.0, 0.05);
  // Exactly the rotated gravity, whatever the small tilt.
  const Eigen::Matrix3d R_world_imu = s.T_world_body.linear() * extrinsics.T_body_imu.linear();
  const Eigen::Vector3d expected = R_world_imu.transpose() * Eigen::Vector3d(0, 0, 9.81);
  EXPECT_LT((s.accel_imu_mps2 - expected).norm(), 0.02);
  EXPECT_LT(s.gyro_imu_radps.norm(), 1e-3);
}

}  // namespace
}  // namespace sim
