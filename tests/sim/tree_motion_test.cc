// Tests moving trees in the Embree scene (EmbreeScene::PoseTrees): hits follow an analytic sway
// at each ray's time, a sweep's trunk points lie on the trunk swayed to their firing times, and
// an unposed moving scene gives the static scene's sweep.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "common/units.h"
#include "sim/embree_scene.h"
#include "sim/lidar.h"
#include "worlds/generate.h"
#include "worlds/meshes.h"

using glio::units::kPi;

namespace sim {
namespace {

constexpr double kAmplitudeRad = 0.03;
constexpr double kFrequencyHz = 2.0;

Eigen::Vector2d Sway(int tree, double t_s) {
  const double phase = 2.0 * kPi * kFrequencyHz * t_s + tree;
  return Eigen::Vector2d(0.5 * kAmplitudeRad * std::cos(phase), kAmplitudeRad * std::sin(phase));
}

Eigen::Matrix3d SwayRotation(int tree, double t_s) {
  const Eigen::Vector2d a = Sway(tree, t_s);
  return (Eigen::AngleAxisd(a.x(), Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(a.y(), Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}

// Four bare trunks (0.1 m radius, 2 m tall) 4 m around the origin.
struct FourTrunks {
  std::vector<worlds::Tree> trees;
  worlds::Mesh trunks;
  std::vector<int> trunk_first, canopy_first;
  worlds::Mesh no_canopies;
  FourTrunks() {
    const Eigen::Vector2d xy[4] = {{4, 0}, {0, 4}, {-4, 0}, {0, -4}};
    for (const Eigen::Vector2d& p : xy) {
      worlds::Tree t;
      t.base_m = Eigen::Vector3d(p.x(), p.y(), 0.0);
      t.trunk_radius_m = 0.1;
      t.trunk_height_m = 2.0;
      trunk_first.push_back(static_cast<int>(trunks.triangles.size()));
      canopy_first.push_back(0);
      worlds::AppendTrunk(t, &trunks);
      trees.push_back(t);
    }
    trunk_first.push_back(static_cast<int>(trunks.triangles.size()));
    canopy_first.push_back(0);
  }
  SceneMeshes Meshes() const {
    SceneMeshes m;
    m.trunks = &trunks;
    m.canopies = &no_canopies;
    m.trunk_first = &trunk_first;
    m.canopy_first = &canopy_first;
    m.trees = &trees;
    return m;
  }
};

TEST(TreeMotionTest, HitsFollowTheSwayAtTheRayTime) {
  const FourTrunks f;
  EmbreeScene moving(f.Meshes(), true);
  const EmbreeScene still(f.Meshes(), false);
  moving.PoseTrees(Sway, 0.0, 0.1);
  const Eigen::Vector3d base = f.trees[0].base_m;
  int hits = 0;
  for (int k = 0; k <= 40; ++k) {
    const double t = 0.1 * k / 40.0;
    for (double h : {0.5, 1.0, 1.9}) {
      const Eigen::Vector3d o(0.0, 0.01, h), d = Eigen::Vector3d::UnitX();
      const auto hit = moving.Intersect(o, d, 0.0, 100.0, t);
      // The same ray in the tree's unswayed frame, against the static trunk.
      const Eigen::Matrix3d Rt = SwayRotation(0, t).transpose();
      const auto expected = still.Intersect(base + Rt * (o - base), Rt * d, 0.0, 100.0);
      ASSERT_EQ(hit.has_value(), expected.has_value()) << "t " << t << " h " << h;
      if (!hit) continue;
      ++hits;
      EXPECT_EQ(hit->tree, 0);
      // Matrices are interpolated linearly between 25 ms steps: < 1 mm here.
      EXPECT_NEAR(hit->range_m, expected->range_m, 1e-3) << "t " << t << " h " << h;
    }
  }
  EXPECT_GT(hits, 100);
  // The sway is visible: at h = 1.9 m the trunk moves by up to 5.7 cm.
  const auto a = moving.Intersect({0.0, 0.01, 1.9}, Eigen::Vector3d::UnitX(), 0.0, 100.0, 0.0);
  const auto b = moving.Intersect({0.0, 0.01, 1.9}, Eigen::Vector3d::UnitX(), 0.0, 100.0, 0.075);
  ASSERT_TRUE(a && b);
  EXPECT_GT(std::abs(a->range_m - b->range_m), 0.02);
}

TEST(TreeMotionTest, SweepPointsLieOnTheTrunkSwayedToTheirFiringTimes) {
  const FourTrunks f;
  EmbreeScene scene(f.Meshes(), true);
  LidarConfig config;
  config.preset = "vlp16";
  config.range_noise_sigma_m = 0.0;
  config.dropout_prob = 0.0;
  const LidarModel model(config);
  const double t_start = 3.0;
  scene.PoseTrees(Sway, t_start, t_start + model.sweep_period_s());
  const LidarPoseFn pose = [](double) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(0, 0, 1.0);
    return T;
  };
  Rng rng(1);
  const fusion::PointCloud cloud = SimulateSweep(model, scene, pose, t_start, &rng);
  ASSERT_GT(cloud.size(), 100u);
  int on_swayed = 0, on_unswayed = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d p = cloud.points_lidar[i].cast<double>() + Eigen::Vector3d(0, 0, 1.0);
    const double t = cloud.t_start_s + cloud.time_offset_s[i];
    int tree = 0;
    for (int k = 1; k < 4; ++k) {
      if ((p.head<2>() - f.trees[k].base_m.head<2>()).norm() <
          (p.head<2>() - f.trees[tree].base_m.head<2>()).norm()) {
        tree = k;
      }
    }
    const Eigen::Vector3d base = f.trees[static_cast<std::size_t>(tree)].base_m;
    auto on_trunk = [&](const Eigen::Matrix3d& R) {
      const Eigen::Vector3d local = R.transpose() * (p - base);
      const double r = local.head<2>().norm();  // 10-gon: between 0.951 r and r
      return r > 0.951 * 0.1 - 2e-3 && r < 0.1 + 2e-3;
    };
    on_swayed += on_trunk(SwayRotation(tree, t)) ? 1 : 0;
    on_unswayed += on_trunk(Eigen::Matrix3d::Identity()) ? 1 : 0;
  }
  EXPECT_EQ(on_swayed, static_cast<int>(cloud.size()));
  EXPECT_LT(on_unswayed, 0.7 * static_cast<double>(cloud.size()));
}

TEST(TreeMotionTest, UnposedMovingSceneGivesTheStaticSweep) {
  worlds::WorldConfig config;
  config.rows = 3;
  config.row_length_m = 15.0;
  config.foliage.volumetric = true;
  const worlds::World world = worlds::GenerateWorld(config, worlds::RouteConfig{}, 2);
  const EmbreeScene still(world);
  EmbreeScene moving(world, true);
  moving.PoseTrees([](int, double) { return Eigen::Vector2d::Zero(); }, 0.0, 0.1);
  LidarConfig lidar;
  lidar.preset = "vlp16";
  const LidarModel model(lidar);
  const LidarPoseFn pose = [](double) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(7.5, 1.75, 1.2);
    return T;
  };
  Rng rng_a(3), rng_b(3);
  const fusion::PointCloud a = SimulateSweep(model, still, pose, 0.0, &rng_a);
  const fusion::PointCloud b = SimulateSweep(model, moving, pose, 0.0, &rng_b);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 1000u);
  int differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if ((a.points_lidar[i] - b.points_lidar[i]).norm() > 1e-5f) ++differ;
  }
  EXPECT_EQ(differ, 0);
  EXPECT_EQ(a.ring, b.ring);
}

}  // namespace
}  // namespace sim
