// Tests the Embree orchard scene (sim/embree_scene.h): surfaces are told apart and canopy
// crossings are counted.
#include "sim/embree_scene.h"

#include <gtest/gtest.h>

#include "test_meshes.h"

namespace sim {
namespace {

using sim_test::AddQuad;

worlds::Mesh Sheet(float x_m) {
  worlds::Mesh m;
  AddQuad(&m, {x_m, -5, -5}, {x_m, 5, -5}, {x_m, 5, 5}, {x_m, -5, 5});
  return m;
}

TEST(EmbreeSceneTest, HitsNameTheirSurfaceAndRange) {
  worlds::Mesh canopies = Sheet(2.0f);
  const worlds::Mesh second = Sheet(3.0f);
  for (const Eigen::Vector3i& t : second.triangles) {
    canopies.triangles.push_back(t + Eigen::Vector3i::Constant(4));
  }
  canopies.vertices.insert(canopies.vertices.end(), second.vertices.begin(), second.vertices.end());
  const EmbreeScene scene(Sheet(6.0f), Sheet(4.0f), canopies);
  EXPECT_EQ(scene.num_triangles(), 8u);
  const Eigen::Vector3d o = Eigen::Vector3d::Zero(), x = Eigen::Vector3d::UnitX();
  auto hit = scene.Intersect(o, x, 0.0, 100.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->surface, EmbreeScene::Surface::kCanopy);
  EXPECT_NEAR(hit->range_m, 2.0, 1e-5);
  EXPECT_NEAR(std::abs(hit->normal_world.x()), 1.0, 1e-6);
  hit = scene.Intersect(o, x, 3.5, 100.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->surface, EmbreeScene::Surface::kTrunk);
  EXPECT_FALSE(scene.Intersect(o, -x, 0.0, 100.0).has_value());
  // Two canopy layers before the trunk: blocked; stopping short of the trunk: two crossings.
  EXPECT_EQ(scene.CountCanopyCrossings(o, x, 100.0, 10), -1);
  EXPECT_EQ(scene.CountCanopyCrossings(o, x, 3.9, 10), 2);
  EXPECT_EQ(scene.CountCanopyCrossings(o, x, 3.9, 1), 1);
  EXPECT_EQ(scene.CountCanopyCrossings(o, -x, 100.0, 10), 0);
}

TEST(EmbreeSceneTest, RejectsBadTriangleIndices) {
  worlds::Mesh bad = Sheet(1.0f);
  bad.triangles.back().z() = 9;
  EXPECT_THROW(EmbreeScene(bad, {}, {}), std::runtime_error);
}

}  // namespace
}  // namespace sim
