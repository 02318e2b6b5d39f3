// Tests the Beer-Lambert crown medium (sim/foliage_medium.h) in the Embree scene: gap fraction
// exp(-G LAD L), returns spread through the crown depth, draws fixed by the seed and new per
// sweep, the sky-path query, and volumetric sweeps identical for one and two threads.
#include "worlds/foliage.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "sim/embree_scene.h"
#include "sim/lidar.h"
#include "worlds/generate.h"

namespace sim {
namespace {

// A 2.4 m tall ellipsoid crown of radius 0.6 m on the axis x = 5, y = 0 (widest at z = 1.54).
worlds::Crown OneCrown(double lad_m2pm3) {
  worlds::Crown c;
  c.bottom_m = Eigen::Vector3d(5.0, 0.0, 0.7);
  c.radius_m = 0.6;
  c.height_m = 2.4;
  c.widest_frac = 0.35;
  c.lad_m2pm3 = lad_m2pm3;
  c.g_function = 0.5;
  return c;
}

struct CrownScene {
  std::vector<worlds::Crown> crowns;
  std::unique_ptr<EmbreeScene> scene;
  explicit CrownScene(std::vector<worlds::Crown> c) : crowns(std::move(c)) {
    SceneMeshes m;
    m.crowns = &crowns;
    scene = std::make_unique<EmbreeScene>(m, false);
  }
};

TEST(FoliageMediumTest, GapFractionFollowsBeerLambert) {
  const double lad = 3.7, g = 0.5;
  const CrownScene s({OneCrown(lad)});
  const Eigen::Vector3d dir = Eigen::Vector3d::UnitX();
  const double z_widest = 0.7 + 0.35 * 2.4;
  // Horizontal lines at offsets b from the axis: chord 2 sqrt(r^2 - b^2).
  for (double b : {0.0, 0.3, 0.5, 0.58}) {
    const Eigen::Vector3d o(0.0, b, z_widest);
    const double chord = 2.0 * std::sqrt(0.36 - b * b);
    const int n = 20000;
    int passed = 0;
    for (int k = 0; k < n; ++k) {
      const auto hit = s.scene->Intersect(o, dir, 0.0, 100.0, 0.0, 77, static_cast<unsigned>(k));
      passed += hit ? 0 : 1;
    }
    const double expected = std::exp(-g * lad * chord);
    const double sigma = std::sqrt(expected * (1.0 - expected) / n);
    EXPECT_NEAR(static_cast<double>(passed) / n, expected, 4.0 * sigma + 1e-4) << "b " << b;
  }
}

TEST(FoliageMediumTest, ReturnsAreSpreadThroughTheCrownDepth) {
  const double lad = 3.7, mu = 0.5 * lad;
  const CrownScene s({OneCrown(lad)});
  const Eigen::Vector3d o(0.0, 0.0, 0.7 + 0.35 * 2.4), dir = Eigen::Vector3d::UnitX();
  const double entry = 5.0 - 0.6, chord = 1.2;
  std::vector<double> depth;
  for (int k = 0; k < 20000; ++k) {
    const auto hit = s.scene->Intersect(o, dir, 0.0, 100.0, 0.0, 3, static_cast<unsigned>(k));
    if (!hit) continue;
    ASSERT_EQ(hit->surface, EmbreeScene::Surface::kCanopy);
    depth.push_back(hit->range_m - entry);
  }
  ASSERT_GT(depth.size(), 15000u);
  // Depth CDF of a truncated exponential: F(x) = (1 - e^-mu x) / (1 - e^-mu L).
  std::sort(depth.begin(), depth.end());
  const double norm = 1.0 - std::exp(-mu * chord);
  for (double q : {0.1, 0.25, 0.5, 0.75, 0.9}) {
    const double x = depth[static_cast<std::size_t>(q * static_cast<double>(depth.size()))];
    EXPECT_NEAR((1.0 - std::exp(-mu * x)) / norm, q, 0.015) << "quantile " << q;
  }
  EXPECT_GE(depth.front(), -1e-4);
  EXPECT_LE(depth.back(), chord + 1e-4);
  // Not a surface: the median return lies about 0.3 m deep.
  EXPECT_GT(depth[depth.size() / 2], 0.25);
}

TEST(FoliageMediumTest, DrawsAreFixedBySeedAndRayAndDifferBetweenSeeds) {
  const CrownScene s({OneCrown(3.7)});
  const Eigen::Vector3d o(0.0, 0.1, 1.5), dir = Eigen::Vector3d::UnitX();
  int differ = 0;
  for (unsigned k = 0; k < 500; ++k) {
    const auto a = s.scene->Intersect(o, dir, 0.0, 100.0, 0.0, 11, k);
    const auto b = s.scene->Intersect(o, dir, 0.0, 100.0, 0.0, 11, k);
    const auto c = s.scene->Intersect(o, dir, 0.0, 100.0, 0.0, 12, k);
    ASSERT_EQ(a.has_value(), b.has_value());
    if (a) {
      ASSERT_EQ(a->range_m, b->range_m);
    }
    if (a.has_value() != c.has_value() || (a && c && a->range_m != c->range_m)) ++differ;
  }
  EXPECT_GT(differ, 450);
}

TEST(FoliageMediumTest, SkyPathSumsTheCrownChordsAndWoodBlocks) {
  worlds::Crown second = OneCrown(3.7);
  second.bottom_m.x() = 8.0;
  const CrownScene s({OneCrown(3.7), second});
  const Eigen::Vector3d o(0.0, 0.0, 0.7 + 0.35 * 2.4);
  EXPECT_NEAR(s.scene->FoliagePathM(o, Eigen::Vector3d::UnitX(), 1e4), 2.4, 1e-4);
  EXPECT_NEAR(s.scene->FoliagePathM(o, Eigen::Vector3d::UnitX(), 6.0), 1.2, 1e-4);
  EXPECT_NEAR(s.scene->FoliagePathM(o, -Eigen::Vector3d::UnitX(), 1e4), 0.0, 1e-12);
  // A trunk (closed box) between the crowns blocks the sky ray.
  worlds::Mesh wood;
  const int v0 = 0;
  for (float x : {6.4f, 6.6f}) {
    for (float y : {-0.1f, 0.1f}) {
      for (float z : {0.0f, 3.0f}) wood.vertices.emplace_back(x, y, z);
    }
  }
  const int f[12][3] = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}, {0, 4, 5}, {0, 5, 1},
                        {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
  for (const auto& t : f) wood.triangles.emplace_back(v0 + t[0], v0 + t[1], v0 + t[2]);
  std::vector<worlds::Crown> crowns = {OneCrown(3.7), second};
  SceneMeshes m;
  m.crowns = &crowns;
  m.trunks = &wood;
  const EmbreeScene blocked(m, false);
  EXPECT_EQ(blocked.FoliagePathM(o, Eigen::Vector3d::UnitX(), 1e4), -1.0);
  EXPECT_NEAR(blocked.FoliagePathM(o, Eigen::Vector3d::UnitX(), 6.0), 1.2, 1e-4);
}

// A small volumetric orchard and a sensor in its middle lane.
struct VolumetricOrchard {
  worlds::World world;
  std::unique_ptr<EmbreeScene> scene;
  Eigen::Isometry3d T_world_lidar = Eigen::Isometry3d::Identity();
  VolumetricOrchard() {
    worlds::WorldConfig config;
    config.rows = 3;
    config.row_length_m = 20.0;
    config.foliage.volumetric = true;
    world = worlds::GenerateWorld(config, worlds::RouteConfig{}, 9);
    scene = std::make_unique<EmbreeScene>(world);
    T_world_lidar.translation() = Eigen::Vector3d(10.0, 1.75, 1.2);
  }
};

bool SameCloud(const fusion::PointCloud& a, const fusion::PointCloud& b) {
  return a.points_lidar.size() == b.points_lidar.size() &&
         std::equal(a.points_lidar.begin(), a.points_lidar.end(), b.points_lidar.begin()) &&
         a.intensity == b.intensity && a.ring == b.ring && a.time_offset_s == b.time_offset_s;
}

TEST(FoliageSweepTest, SweepsRepeatForASeedDifferPerSweepAndIgnoreThreads) {
  const VolumetricOrchard f;
  LidarConfig config;
  config.preset = "vlp16";
  config.range_noise_sigma_m = 0.0;
  config.dropout_prob = 0.0;
  const LidarModel model(config);
  const Eigen::Isometry3d T = f.T_world_lidar;
  const LidarPoseFn pose = [&T](double) { return T; };
  fusion::PointCloud one, two, next;
  Rng rng_a(4), rng_b(4);
  tbb::task_arena(1).execute([&] { one = SimulateSweep(model, *f.scene, pose, 0.0, &rng_a); });
  tbb::task_arena(2).execute([&] { two = SimulateSweep(model, *f.scene, pose, 0.0, &rng_b); });
  EXPECT_TRUE(SameCloud(one, two));
  next = SimulateSweep(model, *f.scene, pose, 0.1, &rng_a);
  // The same pose, the next sweep: ray by ray (column, ring), the canopy returns move (new free
  // paths) and the ground and trunk returns stay.
  ASSERT_GT(one.size(), 1000u);
  auto key = [&](const fusion::PointCloud& c, std::size_t i) {
    const double beam = model.FiringTimeOffset(0, c.ring[i]);
    const long column = std::lround((c.time_offset_s[i] - beam) / model.column_period_s());
    return column * model.num_beams() + c.ring[i];
  };
  std::map<long, Eigen::Vector3f> first;
  for (std::size_t i = 0; i < one.size(); ++i) first[key(one, i)] = one.points_lidar[i];
  int moved = 0, still = 0;
  for (std::size_t i = 0; i < next.size(); ++i) {
    const auto it = first.find(key(next, i));
    if (it == first.end()) continue;
    ((it->second - next.points_lidar[i]).norm() > 0.01f ? moved : still) += 1;
  }
  EXPECT_GT(moved, 0.1 * (moved + still));
  EXPECT_GT(still, 0.1 * (moved + still));
  EXPECT_FALSE(SameCloud(one, next));
}

}  // namespace
}  // namespace sim
