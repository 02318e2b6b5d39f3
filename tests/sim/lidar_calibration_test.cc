// Tests the LiDAR's per-beam calibration errors (sim/lidar.h, lidar.calibration.*): rays are cast
// along the true beams and reported along the nominal ones, so the reported points are off by the
// drawn angles and range biases, drawn once per seed.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "common/units.h"
#include "sim/lidar.h"
#include "test_meshes.h"

using glio::units::kDegToRad;

namespace sim {
namespace {

using sim_test::AddQuad;

// Angle between two directions, accurate also for tiny angles.
double AngleRad3f(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const Eigen::Vector3d u = a.cast<double>(), v = b.cast<double>();
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

LidarConfig CleanVlp16() {
  LidarConfig c;
  c.preset = "vlp16";
  c.range_noise_sigma_m = 0.0;
  c.dropout_prob = 0.0;
  return c;
}

fusion::PointCloud StaticSweep(const LidarModel& model, const EmbreeScene& scene) {
  Rng rng(5);
  const LidarPoseFn at_origin = [](double) { return Eigen::Isometry3d::Identity(); };
  return SimulateSweep(model, scene, at_origin, 0.0, &rng);
}

TEST(LidarCalibrationTest, OffByDefaultAndNeedsASeedWhenOn) {
  const LidarModel nominal(CleanVlp16());
  EXPECT_FALSE(nominal.calibrated());
  EXPECT_EQ(&nominal.CastDirectionLidar(3, 5), &nominal.DirectionLidar(3, 5));
  LidarConfig c = CleanVlp16();
  c.calibration.elevation_sigma_deg = 0.01;
  EXPECT_THROW(LidarModel{c}, std::invalid_argument);
  Rng rng(1);
  EXPECT_TRUE(LidarModel(c, &rng).calibrated());
}

TEST(LidarCalibrationTest, BeamErrorsHaveTheirSigmaAndAreFixedPerSeed) {
  LidarCalibrationError cal;
  cal.elevation_sigma_deg = 0.1;
  cal.azimuth_sigma_deg = 0.2;
  cal.range_bias_sigma_m = 0.03;
  Rng a(7), b(7), c(8);
  const LidarBeamErrors ea = DrawLidarBeamErrors(cal, 2000, &a);
  const LidarBeamErrors eb = DrawLidarBeamErrors(cal, 2000, &b);
  const LidarBeamErrors ec = DrawLidarBeamErrors(cal, 2000, &c);
  EXPECT_EQ(ea.elevation_rad, eb.elevation_rad);
  EXPECT_EQ(ea.range_bias_m, eb.range_bias_m);
  EXPECT_NE(ea.azimuth_rad, ec.azimuth_rad);
  auto rms = [](const std::vector<double>& v) {
    double s = 0.0;
    for (double x : v) s += x * x;
    return std::sqrt(s / static_cast<double>(v.size()));
  };
  EXPECT_NEAR(rms(ea.elevation_rad), 0.1 * kDegToRad, 0.1 * 0.1 * kDegToRad);
  EXPECT_NEAR(rms(ea.azimuth_rad), 0.2 * kDegToRad, 0.1 * 0.2 * kDegToRad);
  EXPECT_NEAR(rms(ea.range_bias_m), 0.03, 0.003);
}

TEST(LidarCalibrationTest, CastDirectionsAreTurnedByTheBeamErrors) {
  LidarConfig c = CleanVlp16();
  c.calibration.elevation_sigma_deg = 0.5;
  Rng rng(3);
  const LidarModel model(c, &rng);
  for (int b = 0; b < model.num_beams(); ++b) {
    for (int col : {0, 500, 1700}) {
      // An elevation error turns the beam within its vertical plane by exactly that angle.
      EXPECT_NEAR(AngleRad3f(model.CastDirectionLidar(col, b), model.DirectionLidar(col, b)),
                  std::abs(model.beam_errors().elevation_rad[static_cast<std::size_t>(b)]), 2e-6)
          << "beam " << b << " column " << col;
    }
  }
  c = CleanVlp16();
  c.calibration.azimuth_sigma_deg = 0.5;
  Rng rng2(3);
  const LidarModel az(c, &rng2);
  for (int b = 0; b < az.num_beams(); ++b) {
    const double el = az.preset().beams[static_cast<std::size_t>(b)].elevation_rad;
    const double da = az.beam_errors().azimuth_rad[static_cast<std::size_t>(b)];
    // A yaw error of da moves a beam at elevation el by the great-circle angle of da cos(el).
    const double expected = 2.0 * std::asin(std::cos(el) * std::sin(std::abs(da) / 2.0));
    EXPECT_NEAR(AngleRad3f(az.CastDirectionLidar(100, b), az.DirectionLidar(100, b)), expected,
                2e-6)
        << "beam " << b;
  }
}

TEST(LidarCalibrationTest, GroundPointsLieAlongTheNominalBeamsAtTheTrueRanges) {
  // Ground 2 m below the sensor: the true beam of elevation el + de (< 0) hits it at range
  // 2 / sin(-(el + de)); the point is reported along the nominal elevation el.
  worlds::Mesh ground;
  AddQuad(&ground, {-200, -200, -2}, {200, -200, -2}, {200, 200, -2}, {-200, 200, -2});
  const EmbreeScene scene(ground, worlds::Mesh{}, worlds::Mesh{});
  LidarConfig c = CleanVlp16();
  c.calibration.elevation_sigma_deg = 0.3;
  Rng rng(11);
  const LidarModel model(c, &rng);
  const fusion::PointCloud cloud = StaticSweep(model, scene);
  ASSERT_GT(cloud.size(), 1000u);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::size_t b = cloud.ring[i];
    const double el = model.preset().beams[b].elevation_rad;
    const double true_el = el + model.beam_errors().elevation_rad[b];
    const Eigen::Vector3d p = cloud.points_lidar[i].cast<double>();
    ASSERT_NEAR(std::asin(p.z() / p.norm()), el, 2e-5) << "point " << i << " beam " << b;
    ASSERT_NEAR(p.norm(), 2.0 / std::sin(-true_el), 2e-3 * p.norm()) << "point " << i;
    // ... so the reported ground is off the true ground by the elevation error.
    ASSERT_NEAR(p.z(), -2.0 * std::sin(el) / std::sin(true_el), 2e-3 * p.norm()) << "point " << i;
  }
}

TEST(LidarCalibrationTest, RangeBiasAddsToEveryRangeOfItsBeam) {
  worlds::Mesh wall;
  AddQuad(&wall, {10, -50, -50}, {10, 50, -50}, {10, 50, 50}, {10, -50, 50});
  const EmbreeScene scene(worlds::Mesh{}, worlds::Mesh{}, wall);
  LidarConfig c = CleanVlp16();
  c.calibration.range_bias_sigma_m = 0.05;
  Rng rng(13);
  const LidarModel model(c, &rng);
  const fusion::PointCloud cloud = StaticSweep(model, scene);
  ASSERT_GT(cloud.size(), 100u);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d p = cloud.points_lidar[i].cast<double>();
    // Along its (nominal = true) direction the wall is at 10 / cos(angle to x).
    const double true_range = 10.0 / (p.x() / p.norm());
    ASSERT_NEAR(p.norm() - true_range, model.beam_errors().range_bias_m[cloud.ring[i]], 1e-4)
        << "point " << i;
  }
}

}  // namespace
}  // namespace sim
