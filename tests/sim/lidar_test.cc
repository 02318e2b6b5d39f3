// Tests the spinning LiDAR simulator (sim/lidar.h): geometry of returns, range noise, firing
// times, motion distortion, porous canopies, presets and thread-count determinism.
#include "sim/lidar.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "common/units.h"
#include "test_meshes.h"

using glio::units::kPi;

namespace sim {
namespace {

using sim_test::AddQuad;

worlds::Mesh GroundPlane(float half_size_m) {
  worlds::Mesh m;
  const float h = half_size_m;
  AddQuad(&m, {-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0});
  return m;
}

// Wall x = x_m spanning |y| <= half_y, |z| <= half_z.
worlds::Mesh Wall(float x_m, float half_y, float half_z) {
  worlds::Mesh m;
  AddQuad(&m, {x_m, -half_y, -half_z}, {x_m, half_y, -half_z}, {x_m, half_y, half_z},
          {x_m, -half_y, half_z});
  return m;
}

// Wall of square cells of which a fraction `porosity` (seeded) is left open.
worlds::Mesh PorousWall(float x_m, float half_y, float half_z, float cell_m, double porosity) {
  worlds::Mesh m;
  Rng rng(7);
  for (float y = -half_y; y < half_y; y += cell_m) {
    for (float z = -half_z; z < half_z; z += cell_m) {
      if (rng.Uniform() < porosity) continue;
      AddQuad(&m, {x_m, y, z}, {x_m, y + cell_m, z}, {x_m, y + cell_m, z + cell_m},
              {x_m, y, z + cell_m});
    }
  }
  return m;
}

worlds::Mesh Cylinder(const Eigen::Vector2f& centre, float radius_m, float height_m, int segments) {
  worlds::Mesh m;
  for (int k = 0; k < segments; ++k) {
    const float a0 = static_cast<float>(2.0 * kPi * k / segments);
    const float a1 = static_cast<float>(2.0 * kPi * (k + 1) / segments);
    const Eigen::Vector3f p0(centre.x() + radius_m * std::cos(a0),
                             centre.y() + radius_m * std::sin(a0), 0.0f);
    const Eigen::Vector3f p1(centre.x() + radius_m * std::cos(a1),
                             centre.y() + radius_m * std::sin(a1), 0.0f);
    AddQuad(&m, p0, p1, p1 + Eigen::Vector3f(0, 0, height_m), p0 + Eigen::Vector3f(0, 0, height_m));
  }
  return m;
}

LidarPoseFn StaticPose(const Eigen::Vector3d& p) {
  return [p](double) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = p;
    return T;
  };
}

LidarConfig Config(const std::string& preset, double sigma_m) {
  LidarConfig c;
  c.preset = preset;
  c.range_noise_sigma_m = sigma_m;
  c.dropout_prob = 0.0;
  return c;
}

TEST(LidarConfigTest, DefaultValidatesAndRulesFire) {
  EXPECT_TRUE(Validate(LidarConfig{}).empty());
  LidarConfig c;
  c.min_range_m = 5.0;
  c.max_range_m = 2.0;
  EXPECT_EQ(Validate(c).size(), 1u);
  c = LidarConfig{};
  c.dropout_prob = 1.0;
  EXPECT_EQ(Validate(c).size(), 1u);
  c = LidarConfig{};
  c.preset = "hdl64";
  EXPECT_EQ(Validate(c).size(), 1u);
  EXPECT_THROW(LidarModel{c}, std::invalid_argument);
}

TEST(LidarPresetTest, RubyPlusLayoutIsDenserNearTheHorizon) {
  LidarModel model(LidarConfig{});
  ASSERT_EQ(model.num_beams(), 128);
  EXPECT_EQ(model.num_columns(), 1800);
  const auto& beams = model.preset().beams;
  EXPECT_NEAR(beams.front().elevation_rad * 180 / kPi, -25.0, 1e-6);
  EXPECT_NEAR(beams.back().elevation_rad * 180 / kPi, 15.0, 1e-6);
  double min_gap = 1e9, max_gap = 0, gap_at_horizon = 0;
  for (std::size_t i = 1; i < beams.size(); ++i) {
    const double gap = (beams[i].elevation_rad - beams[i - 1].elevation_rad) * 180 / kPi;
    ASSERT_GT(gap, 0.0) << "beams not sorted by elevation at " << i;
    min_gap = std::min(min_gap, gap);
    max_gap = std::max(max_gap, gap);
    if (beams[i - 1].elevation_rad <= 0 && beams[i].elevation_rad > 0) gap_at_horizon = gap;
  }
  EXPECT_NEAR(gap_at_horizon, 0.1, 1e-6);
  EXPECT_NEAR(min_gap, 0.1, 1e-6);
  EXPECT_GT(max_gap, 0.5);
  // Every laser fires within its block, and the head turns 0.2 deg per block at 10 Hz.
  for (const LidarBeam& b : beams) EXPECT_LT(b.firing_offset_s, model.column_period_s());
  EXPECT_NEAR(model.column_period_s(), 55.56e-6, 1e-8);
  LidarConfig fast;
  fast.rate_hz = 20.0;
  EXPECT_EQ(LidarModel(fast).num_columns(), 900);
}

TEST(LidarPresetTest, OtherPresetsHaveTheirDatasheetLayout) {
  const LidarModel vlp(Config("vlp16", 0.0));
  ASSERT_EQ(vlp.num_beams(), 16);
  for (int r = 0; r < 16; ++r) {
    EXPECT_NEAR(vlp.preset().beams[static_cast<std::size_t>(r)].elevation_rad * 180 / kPi,
                -15.0 + 2.0 * r, 1e-9);
  }
  EXPECT_NEAR(360.0 / vlp.num_columns(), 0.2, 0.002);
  EXPECT_EQ(LidarModel(Config("hdl32", 0.0)).num_beams(), 32);
  const LidarModel os1(Config("os1_64", 0.0));
  EXPECT_EQ(os1.num_beams(), 64);
  EXPECT_EQ(os1.num_columns(), 1024);
}

TEST(LidarTest, DriverStampFollowsConfig) {
  LidarConfig c;
  c.stamp = LidarStamp::kStart;
  EXPECT_DOUBLE_EQ(LidarModel(c).DriverStamp(3.0), 3.0);
  c.stamp = LidarStamp::kEnd;
  EXPECT_DOUBLE_EQ(LidarModel(c).DriverStamp(3.0), 3.1);
}

TEST(LidarTest, StaticScanReturnsPointsOnCylinderAndPlane) {
  const double sigma = 0.03;
  const Eigen::Vector2f centre(4.0f, 1.0f);
  const float radius = 0.3f;
  const EmbreeScene scene(GroundPlane(200.0f), Cylinder(centre, radius, 3.0f, 720), {});
  const LidarModel model(Config("vlp16", sigma));
  const Eigen::Vector3d sensor(0, 0, 1.0);
  Rng rng(1);
  const fusion::PointCloud cloud = SimulateSweep(model, scene, StaticPose(sensor), 0.0, &rng);
  ASSERT_GT(cloud.size(), 1000u);
  int within_3_sigma = 0, on_cylinder = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d p = cloud.points_lidar[i].cast<double>() + sensor;
    const double d_plane = std::abs(p.z());
    const double d_cyl = std::abs((p.head<2>() - centre.cast<double>()).norm() - radius);
    const double d = std::min(d_plane, d_cyl);
    ASSERT_LT(d, 6 * sigma) << "point " << i << " is on no surface";
    if (d < 3 * sigma) ++within_3_sigma;
    if (d_cyl < d_plane) ++on_cylinder;
  }
  EXPECT_GT(within_3_sigma, 0.99 * static_cast<double>(cloud.size()));
  EXPECT_GT(on_cylinder, 50);
  ASSERT_EQ(cloud.intensity.size(), cloud.size());
}

TEST(LidarTest, MeasuredRangeNoiseMatchesConfiguredSigma) {
  const double sigma = 0.03;
  const EmbreeScene scene({}, {}, Wall(10.0f, 100.0f, 100.0f));
  const LidarModel model(Config("vlp16", sigma));
  Rng rng(2);
  const fusion::PointCloud cloud =
      SimulateSweep(model, scene, StaticPose(Eigen::Vector3d::Zero()), 0.0, &rng);
  ASSERT_GT(cloud.size(), 5000u);
  double sum = 0, sum2 = 0;
  for (const Eigen::Vector3f& pf : cloud.points_lidar) {
    const Eigen::Vector3d p = pf.cast<double>();
    const double range = p.norm();
    const double true_range = 10.0 * range / p.x();  // along the same beam
    sum += range - true_range;
    sum2 += (range - true_range) * (range - true_range);
  }
  const double n = static_cast<double>(cloud.size());
  const double mean = sum / n;
  const double measured_sigma = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(measured_sigma / sigma, 1.0, 0.05);
  EXPECT_NEAR(mean, 0.0, 5 * sigma / std::sqrt(n));
}

TEST(LidarTest, PointTimesIncreaseWithTheColumnAndMatchTheSpin) {
  const EmbreeScene scene(GroundPlane(200.0f), {}, {});
  const LidarModel model(Config("rs_ruby_plus_128", 0.0));
  Rng rng(3);
  const double t_start = 12.5;
  const fusion::PointCloud cloud =
      SimulateSweep(model, scene, StaticPose(Eigen::Vector3d(0, 0, 1.5)), t_start, &rng);
  ASSERT_GT(cloud.size(), 100000u);
  EXPECT_DOUBLE_EQ(cloud.t_start_s, t_start);
  const double period = model.column_period_s();
  long previous_column = -1;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const double t = cloud.time_offset_s[i];
    ASSERT_GE(t, 0.0);
    ASSERT_LT(t, model.sweep_period_s());
    // t = column * period + firing offset of the ring, for a whole column number.
    const double column_f = (t - model.preset().beams[cloud.ring[i]].firing_offset_s) / period;
    const long column = std::lround(column_f);
    ASSERT_NEAR(column_f, static_cast<double>(column), 1e-2) << "point " << i;
    ASSERT_GE(column, previous_column) << "point " << i;
    previous_column = column;
    // The point's azimuth is the clockwise spin from yaw pi at its own firing time.
    const Eigen::Vector3f& p = cloud.points_lidar[i];
    const double beam_az = model.preset().beams[cloud.ring[i]].azimuth_offset_rad;
    const double expected = kPi - 2 * kPi * model.config().rate_hz * t + beam_az;
    const double diff = std::remainder(std::atan2(p.y(), p.x()) - expected, 2 * kPi);
    ASSERT_LT(std::abs(diff), 1e-3) << "point " << i;
  }
  EXPECT_GT(previous_column, model.num_columns() - 5);
}

TEST(LidarTest, MovingPastAWallGivesTheSkewOfTheMotion) {
  const double speed = 2.0;
  const EmbreeScene scene({}, {}, Wall(10.0f, 100.0f, 100.0f));
  const LidarModel model(Config("vlp16", 0.0));
  const double t_start = 1.0;
  const LidarPoseFn pose = [&](double t) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(speed * (t - t_start), 0, 0);
    return T;
  };
  Rng rng(4);
  const fusion::PointCloud cloud = SimulateSweep(model, scene, pose, t_start, &rng);
  ASSERT_GT(cloud.size(), 1000u);
  float min_x = 1e9f, max_x = -1e9f;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const double expected_x = 10.0 - speed * cloud.time_offset_s[i];
    ASSERT_NEAR(cloud.points_lidar[i].x(), expected_x, 2e-3) << "point " << i;
    min_x = std::min(min_x, cloud.points_lidar[i].x());
    max_x = std::max(max_x, cloud.points_lidar[i].x());
  }
  // The wall is seen from yaw -80 to +80 deg: about 0.045 s of motion.
  EXPECT_GT(max_x - min_x, 0.07f);
}

class LidarPorosityTest : public ::testing::TestWithParam<double> {};

TEST_P(LidarPorosityTest, PorousCanopyLetsThroughItsOpenFraction) {
  const double porosity = GetParam();
  const float wall_x = 5.0f, half_y = 5.0f, half_z = 1.5f;
  worlds::Mesh backstop = Wall(10.0f, 30.0f, 10.0f);
  const EmbreeScene scene(backstop, {}, PorousWall(wall_x, half_y, half_z, 0.05f, porosity));
  const LidarModel model(Config("vlp16", 0.0));
  Rng rng(5);
  const fusion::PointCloud cloud =
      SimulateSweep(model, scene, StaticPose(Eigen::Vector3d::Zero()), 0.0, &rng);
  int through_wall_area = 0, passed = 0;
  for (const Eigen::Vector3f& p : cloud.points_lidar) {
    if (p.x() <= 0) continue;
    // Only beams aimed at the porous wall (with a margin to its border).
    const float y = wall_x * p.y() / p.x(), z = wall_x * p.z() / p.x();
    if (std::abs(y) > half_y - 0.2f || std::abs(z) > half_z - 0.2f) continue;
    ++through_wall_area;
    if (p.x() > 7.5f) ++passed;
  }
  ASSERT_GT(through_wall_area, 2000);
  EXPECT_NEAR(static_cast<double>(passed) / through_wall_area, porosity, 0.05);
}

INSTANTIATE_TEST_SUITE_P(Porosities, LidarPorosityTest, ::testing::Values(0.1, 0.3, 0.7));

TEST(LidarTest, SameSeedGivesIdenticalSweepsWithOneAndTwoThreads) {
  const EmbreeScene scene(GroundPlane(200.0f), Cylinder({3.0f, 0.0f}, 0.2f, 2.0f, 64),
                          PorousWall(-4.0f, 5.0f, 2.0f, 0.05f, 0.3));
  LidarConfig config = Config("rs_ruby_plus_128", 0.03);
  config.dropout_prob = 0.05;
  config.beam_divergence_rad = 0.003;
  const LidarModel model(config);
  const LidarPoseFn pose = [](double t) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(t, 0.1 * t, 1.2);
    T.linear() = Eigen::AngleAxisd(0.3 * t, Eigen::Vector3d::UnitZ()).matrix();
    return T;
  };
  auto run = [&](int threads, std::uint64_t seed) {
    tbb::task_arena arena(threads);
    fusion::PointCloud cloud;
    arena.execute([&] {
      Rng rng(seed);
      cloud = SimulateSweep(model, scene, pose, 0.0, &rng);
    });
    return cloud;
  };
  const fusion::PointCloud a = run(1, 11), b = run(2, 11), c = run(2, 12);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(
      std::memcmp(a.points_lidar.data(), b.points_lidar.data(), a.size() * sizeof(Eigen::Vector3f)),
      0);
  EXPECT_EQ(a.time_offset_s, b.time_offset_s);
  EXPECT_EQ(a.ring, b.ring);
  EXPECT_EQ(a.intensity, b.intensity);
  const bool differs =
      a.size() != c.size() || std::memcmp(a.points_lidar.data(), c.points_lidar.data(),
                                          a.size() * sizeof(Eigen::Vector3f)) != 0;
  EXPECT_TRUE(differs) << "another seed must give other noise";
}

}  // namespace
}  // namespace sim
