// Micro-relief: the ISO 8608 waves carry the standard's variance, the generated floor has it
// (ensemble over seeds), and tyre ruts have their depth at the wheel tracks and none under the
// trees or in the headlands.
#include "worlds/terrain_roughness.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/units.h"
#include "worlds/generate.h"
#include "worlds/layout.h"

using glio::units::kPi;

namespace worlds {
namespace {

TEST(TerrainRoughness, WavesCarryTheIso8608Variance) {
  Rng rng(3);
  const double gd = 256e-6;  // ISO 8608 class C (geometric mean)
  const std::vector<RoughnessWave> waves = DrawIso8608Waves(gd, 2.83, rng);
  ASSERT_EQ(static_cast<int>(waves.size()), kRoughnessWaves);
  double var = 0.0;
  for (const RoughnessWave& w : waves) var += 0.5 * w.amplitude_m * w.amplitude_m;
  // gd n0^2 (1 / 0.011 - 1 / 2.83)
  const double expected = gd * 0.01 * (1.0 / 0.011 - 1.0 / 2.83);
  EXPECT_NEAR(var, expected, 1e-9 * expected);
  EXPECT_NEAR(Iso8608Variance(gd, 2.83), expected, 1e-12);
  // Gd falls as n^-2: a wave's amplitude^2 / dn scales as n^-2.
  EXPECT_GT(waves.front().amplitude_m, 10.0 * waves.back().amplitude_m);
}

TEST(TerrainRoughness, FloorHeightHasTheStandardVarianceOverSeeds) {
  const double gd = 1024e-6;  // class D
  const Eigen::Vector2d p(12.3, 4.5);
  double sum_z2 = 0.0;
  const int seeds = 400;
  for (int s = 0; s < seeds; ++s) {
    Rng rng(static_cast<std::uint64_t>(1000 + s));
    double z = 0.0;
    for (const RoughnessWave& w : DrawIso8608Waves(gd, 2.0, rng)) {
      const double k = 2.0 * kPi * w.cycles_per_m;
      z += w.amplitude_m *
           std::cos(k * (std::cos(w.direction_rad) * p.x() + std::sin(w.direction_rad) * p.y()) +
                    w.phase_rad);
    }
    sum_z2 += z * z;
  }
  // z is close to Gaussian: the mean of z^2 over N seeds has a relative error sqrt(2 / N) = 7 %.
  EXPECT_NEAR(sum_z2 / seeds, Iso8608Variance(gd, 2.0), 0.25 * Iso8608Variance(gd, 2.0));
}

TEST(TerrainRoughness, GeneratedFloorIsTheSmoothTerrainPlusTheWaves) {
  WorldConfig config;
  config.rows = 3;
  config.row_length_m = 20.0;
  config.terrain.amplitude_m = 0.0;
  const World smooth = GenerateWorld(config, RouteConfig{}, 5);
  config.terrain.roughness_gd_n0_m3 = 256e-6;
  const World rough = GenerateWorld(config, RouteConfig{}, 5);
  config.terrain.roughness_gd_n0_m3 = 4.0 * 256e-6;
  const World rougher = GenerateWorld(config, RouteConfig{}, 5);
  double var = 0.0, ratio_sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < rough.terrain.z_m.size(); i += 97) {
    const double dz = rough.terrain.z_m[i] - smooth.terrain.z_m[i];
    const double dz4 = rougher.terrain.z_m[i] - smooth.terrain.z_m[i];
    var += dz * dz;
    if (std::abs(dz) > 1e-3) {
      ratio_sum += dz4 / dz;
      ++n;
    }
  }
  // Four times the PSD doubles every height (same seed, same waves).
  ASSERT_GT(n, 10);
  EXPECT_NEAR(ratio_sum / n, 2.0, 1e-3);
  EXPECT_GT(var, 0.0);
}

TEST(TerrainRoughness, RutsHaveTheirDepthAtTheWheelTracksOnly) {
  WorldConfig config;
  config.rows = 3;
  config.row_length_m = 20.0;
  config.terrain.amplitude_m = 0.0;
  config.terrain.resolution_m = 0.05;
  config.terrain.rut_depth_m = 0.08;
  config.terrain.rut_width_m = 0.35;
  config.terrain.rut_spacing_m = 1.2;
  const World world = GenerateWorld(config, RouteConfig{}, 2);
  for (int lane = 0; lane < 2; ++lane) {
    const double x = 10.0;
    const double yc = LaneCentreY(config, lane, x);
    EXPECT_NEAR(world.terrain.HeightAt(x, yc - 0.6), -0.08, 0.004);
    EXPECT_NEAR(world.terrain.HeightAt(x, yc + 0.6), -0.08, 0.004);
    // Half depth at half the width from the track centre.
    EXPECT_NEAR(world.terrain.HeightAt(x, yc + 0.6 + 0.175), -0.04, 0.004);
    // Lane centre: the two Gaussian tails, sigma = 0.149 m, 4 sigma away: ~0.
    EXPECT_NEAR(world.terrain.HeightAt(x, yc), 0.0, 0.001);
  }
  // Under the tree rows and in the headland: untouched.
  EXPECT_NEAR(world.terrain.HeightAt(10.0, RowY(config, 1, 10.0)), 0.0, 1e-6);
  EXPECT_NEAR(world.terrain.HeightAt(-2.0, LaneCentreY(config, 0, 0.0) + 0.6), 0.0, 1e-6);
}

}  // namespace
}  // namespace worlds
