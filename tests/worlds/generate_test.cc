// Tests GenerateWorld: determinism, row and tree layout, terrain and its mesh, mesh budgets.
#include "worlds/generate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

#include "common/units.h"
#include "worlds/layout.h"
#include "worlds/rng.h"

using glio::units::kPi;

namespace worlds {
namespace {

bool SameMesh(const Mesh& a, const Mesh& b) {
  return a.vertices.size() == b.vertices.size() && a.triangles.size() == b.triangles.size() &&
         std::memcmp(a.vertices.data(), b.vertices.data(),
                     a.vertices.size() * sizeof(a.vertices[0])) == 0 &&
         std::memcmp(a.triangles.data(), b.triangles.data(),
                     a.triangles.size() * sizeof(a.triangles[0])) == 0;
}

double DistanceToPolyline(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& line) {
  double best = 1e18;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const Eigen::Vector2d d = line[i + 1] - line[i];
    const double t = std::clamp((p - line[i]).dot(d) / d.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (line[i] + t * d - p).norm());
  }
  return best;
}

WorldConfig SmallConfig() {
  WorldConfig config;
  config.rows = 4;
  config.row_length_m = 30.0;
  return config;
}

TEST(GenerateTest, SameSeedGivesIdenticalWorldOtherSeedDiffers) {
  const WorldConfig config = SmallConfig();
  const World a = GenerateWorld(config, RouteConfig{}, 7);
  const World b = GenerateWorld(config, RouteConfig{}, 7);
  const World c = GenerateWorld(config, RouteConfig{}, 8);
  EXPECT_TRUE(SameMesh(a.ground, b.ground));
  EXPECT_TRUE(SameMesh(a.trunks, b.trunks));
  EXPECT_TRUE(SameMesh(a.canopies, b.canopies));
  EXPECT_EQ(a.terrain.z_m, b.terrain.z_m);
  ASSERT_EQ(a.trees.size(), b.trees.size());
  for (std::size_t i = 0; i < a.trees.size(); ++i) EXPECT_EQ(a.trees[i].base_m, b.trees[i].base_m);
  EXPECT_FALSE(SameMesh(a.canopies, c.canopies));
  EXPECT_NE(a.terrain.z_m, c.terrain.z_m);
  EXPECT_NE(a.trees.front().base_m, c.trees.front().base_m);
}

TEST(GenerateTest, RowAndTreeSpacingMatchTheConfigWithinTheJitter) {
  for (double spacing : {1.2, 2.0}) {
    WorldConfig config = SmallConfig();
    config.tree_spacing_m = spacing;
    config.position_jitter_m = 0.08;
    const World world = GenerateWorld(config, RouteConfig{}, 3);
    std::map<int, std::vector<const Tree*>> by_row;
    for (const Tree& t : world.trees) by_row[t.row].push_back(&t);
    ASSERT_EQ(static_cast<int>(by_row.size()), config.rows);
    const double jitter = config.position_jitter_m;
    for (auto& [row, trees] : by_row) {
      double mean_y = 0.0;
      for (const Tree* t : trees) {
        EXPECT_LE(std::abs(t->base_m.y() - row * config.row_spacing_m), jitter + 1e-9);
        mean_y += t->base_m.y() / static_cast<double>(trees.size());
      }
      EXPECT_NEAR(mean_y, row * config.row_spacing_m, jitter);
      // Gaps are whole multiples of the spacing (missing trees) up to twice the jitter.
      for (std::size_t i = 1; i < trees.size(); ++i) {
        const double dx = trees[i]->base_m.x() - trees[i - 1]->base_m.x();
        const double k = std::round(dx / spacing);
        EXPECT_GE(k, 1.0);
        EXPECT_LE(std::abs(dx - k * spacing), 2.0 * jitter + 1e-9)
            << "row " << row << " tree " << i;
      }
      EXPECT_GE(trees.front()->base_m.x(), -jitter);
      EXPECT_LE(trees.back()->base_m.x(), config.row_length_m + jitter);
    }
  }
}

TEST(GenerateTest, NoTrunkWithinOneMetreOfALaneCentreLine) {
  for (double curvature : {0.0, 2.5}) {
    WorldConfig config = SmallConfig();
    config.row_curvature_m = curvature;
    const World world = GenerateWorld(config, RouteConfig{}, 5);
    ASSERT_EQ(static_cast<int>(world.lanes.size()), config.rows - 1);
    for (const Lane& lane : world.lanes) {
      EXPECT_NEAR(lane.centre_line.front().x(), 0.0, 1e-12);
      EXPECT_NEAR(lane.centre_line.back().x(), config.row_length_m, 1e-12);
      for (std::size_t i = 0; i < world.trees.size(); ++i) {
        const Tree& t = world.trees[i];
        EXPECT_GE(DistanceToPolyline(t.base_m.head<2>(), lane.centre_line) - t.trunk_radius_m, 1.0)
            << "lane " << lane.index << " tree " << i;
      }
    }
  }
}

TEST(GenerateTest, TreesStandOnTheTerrainAndVary) {
  const World world = GenerateWorld(SmallConfig(), RouteConfig{}, 9);
  double r_min = 1e9, r_max = 0.0;
  for (const Tree& t : world.trees) {
    EXPECT_NEAR(t.base_m.z(), world.terrain.HeightAt(t.base_m.x(), t.base_m.y()), 1e-9);
    EXPECT_NEAR(t.axis.norm(), 1.0, 1e-12);
    EXPECT_GT(t.axis.z(), std::cos(4.01 * kPi / 180.0));
    EXPECT_LT(t.canopy_bottom_m, t.canopy_top_m);
    r_min = std::min(r_min, t.canopy_radius_m);
    r_max = std::max(r_max, t.canopy_radius_m);
  }
  EXPECT_GT(r_max - r_min, 0.02);
}

TEST(GenerateTest, MissingTreesFollowTheProbability) {
  WorldConfig config = SmallConfig();
  config.rows = 10;
  config.row_length_m = 120.0;
  config.missing_tree_prob = 0.2;
  const World world = GenerateWorld(config, RouteConfig{}, 2);
  const double positions =
      config.rows * (std::floor(config.row_length_m / config.tree_spacing_m) + 1);
  EXPECT_NEAR(1.0 - static_cast<double>(world.trees.size()) / positions, 0.2, 0.03);
}

TEST(GenerateTest, TerrainHasTheConfiguredAmplitudeSlopeAndExtent) {
  WorldConfig config = SmallConfig();
  config.terrain.amplitude_m = 0.3;
  config.terrain.slope_pct = 4.0;
  const World world = GenerateWorld(config, RouteConfig{}, 4);
  const Heightfield& h = world.terrain;
  double peak = 0.0;
  for (int iy = 0; iy < h.ny; ++iy) {
    for (int ix = 0; ix < h.nx; ++ix) {
      const double x = h.x0_m + ix * h.resolution_m;
      peak = std::max(peak, std::abs(h.z_m[iy * h.nx + ix] - 0.04 * x));
    }
  }
  EXPECT_NEAR(peak, 0.3, 1e-5);
  EXPECT_LE(h.x0_m, -config.headland_m);
  EXPECT_GE(h.x0_m + (h.nx - 1) * h.resolution_m, config.row_length_m + config.headland_m);
  EXPECT_LE(h.y0_m, -config.row_spacing_m);
  EXPECT_GE(h.y0_m + (h.ny - 1) * h.resolution_m, (config.rows) * config.row_spacing_m);
  EXPECT_TRUE(world.bounds.contains(Eigen::Vector2d(0.0, 0.0)));
  EXPECT_EQ(world.origin.lat_deg, config.origin.lat_deg);
  EXPECT_EQ(world.origin.alt_m, config.origin.alt_m);
}

// Vertical line through the ground mesh, tested against every triangle.
TEST(GenerateTest, HeightAtMatchesTheGroundMesh) {
  WorldConfig config = SmallConfig();
  config.rows = 2;
  config.row_length_m = 6.0;
  config.terrain.amplitude_m = 0.4;
  config.terrain.wavelength_m = 3.0;
  const World world = GenerateWorld(config, RouteConfig{}, 6);
  Rng rng(1);
  for (int k = 0; k < 100; ++k) {
    const Eigen::Vector2d p(rng.Uniform(world.bounds.min().x(), world.bounds.max().x()),
                            rng.Uniform(world.bounds.min().y(), world.bounds.max().y()));
    int hits = 0;
    for (const Eigen::Vector3i& tri : world.ground.triangles) {
      const Eigen::Vector3d a = world.ground.vertices[tri[0]].cast<double>();
      const Eigen::Vector3d b = world.ground.vertices[tri[1]].cast<double>();
      const Eigen::Vector3d c = world.ground.vertices[tri[2]].cast<double>();
      const Eigen::Vector3d n = (b - a).cross(c - a);
      EXPECT_GT(n.z(), 0.0);
      auto side = [&](const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
        return (v.x() - u.x()) * (p.y() - u.y()) - (v.y() - u.y()) * (p.x() - u.x());
      };
      if (side(a, b) < 0.0 || side(b, c) < 0.0 || side(c, a) < 0.0) continue;
      const double z = a.z() - (n.x() * (p.x() - a.x()) + n.y() * (p.y() - a.y())) / n.z();
      EXPECT_NEAR(world.terrain.HeightAt(p.x(), p.y()), z, 1e-5) << "sample " << k;
      ++hits;
    }
    EXPECT_GE(hits, 1) << "sample " << k;
  }
}

TEST(GenerateTest, DefaultOrchardStaysWithinTheTriangleBudget) {
  const World world = GenerateWorld(WorldConfig{}, RouteConfig{}, 1);
  const std::size_t total = world.ground.triangles.size() + world.trunks.triangles.size() +
                            world.canopies.triangles.size();
  EXPECT_LE(total, 600000u);
  EXPECT_EQ(world.canopy_first_triangle.size(), world.trees.size() + 1);
  EXPECT_EQ(static_cast<std::size_t>(world.canopy_first_triangle.back()),
            world.canopies.triangles.size());
  EXPECT_EQ(world.rows.size(), 6u);
}

TEST(GenerateTest, DefaultConfigsValidate) {
  EXPECT_TRUE(Validate(WorldConfig{}).empty());
  EXPECT_TRUE(Validate(RouteConfig{}, WorldConfig{}).empty());
  WorldConfig short_headland;
  short_headland.headland_m = 3.0;
  EXPECT_EQ(Validate(RouteConfig{}, short_headland).size(), 1u);
}

}  // namespace
}  // namespace worlds
