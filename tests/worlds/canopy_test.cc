// Tests the porous canopy meshes: the open fraction seen by straight lines equals the porosity.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/units.h"
#include "worlds/generate.h"
#include "worlds/meshes.h"

using glio::units::kPi;

namespace worlds {
namespace {

// Hits of a grid of parallel lines (direction `dir`, spacing `step_m`) with the triangles
// [first, last) of `mesh`: true where a line crosses at least one triangle. A line parallel to
// dir meets a triangle iff its foot on the plane normal to dir lies in the projected triangle.
std::vector<bool> LineGridHits(const Mesh& mesh,
                               int first,
                               int last,
                               const Eigen::Vector3d& dir,
                               const Eigen::Vector3d& centre,
                               double half_extent_m,
                               double step_m,
                               int* grid_n) {
  const Eigen::Vector3d d = dir.normalized();
  const Eigen::Vector3d helper =
      std::abs(d.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d e1 = d.cross(helper).normalized();
  const Eigen::Vector3d e2 = d.cross(e1);
  const int n = static_cast<int>(std::ceil(2.0 * half_extent_m / step_m));
  *grid_n = n;
  std::vector<bool> hit(static_cast<std::size_t>(n) * n, false);
  auto grid = [&](double coord) { return (coord + half_extent_m) / step_m - 0.5; };
  for (int t = first; t < last; ++t) {
    Eigen::Vector2d p[3];
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d v = mesh.vertices[mesh.triangles[t][k]].cast<double>() - centre;
      p[k] = Eigen::Vector2d(v.dot(e1), v.dot(e2));
    }
    const double area =
        (p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x();
    if (std::abs(area) < 1e-14) continue;
    const double sign = area > 0.0 ? 1.0 : -1.0;
    const int i0 =
        std::max(0, static_cast<int>(std::floor(grid(std::min({p[0].x(), p[1].x(), p[2].x()})))));
    const int i1 = std::min(
        n - 1, static_cast<int>(std::ceil(grid(std::max({p[0].x(), p[1].x(), p[2].x()})))));
    const int j0 =
        std::max(0, static_cast<int>(std::floor(grid(std::min({p[0].y(), p[1].y(), p[2].y()})))));
    const int j1 = std::min(
        n - 1, static_cast<int>(std::ceil(grid(std::max({p[0].y(), p[1].y(), p[2].y()})))));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const Eigen::Vector2d q(-half_extent_m + (i + 0.5) * step_m,
                                -half_extent_m + (j + 0.5) * step_m);
        bool inside = true;
        for (int k = 0; k < 3 && inside; ++k) {
          const Eigen::Vector2d a = p[k], b = p[(k + 1) % 3];
          const double edge = (b - a).x() * (q - a).y() - (b - a).y() * (q - a).x();
          inside = sign * edge >= 0.0;
        }
        if (inside) hit[static_cast<std::size_t>(j) * n + i] = true;
      }
    }
  }
  return hit;
}

// A small orchard whose first tree is measured.
World SmallWorld(double porosity) {
  WorldConfig config;
  config.rows = 2;
  config.row_length_m = 4.0;
  config.canopy_porosity = porosity;
  return GenerateWorld(config, RouteConfig{}, 11);
}

// Open fraction of tree 0's canopy for lines along `dir`: among the lines that cross the closed
// (porosity 0) canopy of the same tree, the fraction that misses every triangle at `porosity`.
double OpenFraction(double porosity, const Eigen::Vector3d& dir, int* lines_through) {
  const World closed = SmallWorld(0.0);
  const World porous = SmallWorld(porosity);
  const Tree& tree = closed.trees.front();
  const Eigen::Vector3d centre(tree.canopy_xy_m.x(), tree.canopy_xy_m.y(),
                               tree.base_m.z() + 0.5 * (tree.canopy_bottom_m + tree.canopy_top_m));
  const double half = 0.5 * (tree.canopy_top_m - tree.canopy_bottom_m) + 0.2;
  int n = 0;
  const std::vector<bool> shape =
      LineGridHits(closed.canopies, closed.canopy_first_triangle[0],
                   closed.canopy_first_triangle[1], dir, centre, half, 0.01, &n);
  const std::vector<bool> leaves =
      LineGridHits(porous.canopies, porous.canopy_first_triangle[0],
                   porous.canopy_first_triangle[1], dir, centre, half, 0.01, &n);
  int through = 0, open = 0;
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (!shape[i]) continue;
    ++through;
    if (!leaves[i]) ++open;
  }
  *lines_through = through;
  return through > 0 ? static_cast<double>(open) / through : 0.0;
}

TEST(CanopyTest, OpenFractionOfStraightLinesEqualsPorosity) {
  const Eigen::Vector3d directions[] = {
      Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
      Eigen::Vector3d(std::cos(0.5), std::sin(0.5), std::tan(10.0 * kPi / 180.0))};
  for (double porosity : {0.0, 0.1, 0.3, 0.5, 0.8, 1.0}) {
    for (int d = 0; d < 3; ++d) {
      int through = 0;
      const double open = OpenFraction(porosity, directions[d], &through);
      EXPECT_GT(through, 5000) << "direction " << d;
      EXPECT_NEAR(open, porosity, 0.05) << "porosity " << porosity << " direction " << d;
    }
  }
}

TEST(CanopyTest, ClosedShellHasTheConfiguredSize) {
  const World world = SmallWorld(0.0);
  const Tree& tree = world.trees.front();
  Eigen::AlignedBox3d box;
  for (int t = world.canopy_first_triangle[0]; t < world.canopy_first_triangle[1]; ++t) {
    for (int k = 0; k < 3; ++k) {
      box.extend(world.canopies.vertices[world.canopies.triangles[t][k]].cast<double>());
    }
  }
  EXPECT_NEAR(box.min().z(), tree.base_m.z() + tree.canopy_bottom_m, 1e-4);
  EXPECT_NEAR(box.max().z(), tree.base_m.z() + tree.canopy_top_m, 1e-4);
  EXPECT_NEAR(0.5 * box.sizes().x(), tree.canopy_radius_m, 0.02);
  EXPECT_NEAR(0.5 * box.sizes().y(), tree.canopy_radius_m, 0.02);
}

TEST(CanopyTest, TrunkReachesTheCanopyAndSinksIntoTheGround) {
  const World world = SmallWorld(0.3);
  for (std::size_t i = 0; i < world.trees.size(); ++i) {
    const Tree& tree = world.trees[i];
    double z_min = 1e9, z_max = -1e9;
    for (int t = world.trunk_first_triangle[i]; t < world.trunk_first_triangle[i + 1]; ++t) {
      for (int k = 0; k < 3; ++k) {
        const double z = world.trunks.vertices[world.trunks.triangles[t][k]].z();
        z_min = std::min(z_min, z);
        z_max = std::max(z_max, z);
      }
    }
    EXPECT_LT(z_min, tree.base_m.z()) << "tree " << i;
    EXPECT_NEAR(z_max, tree.base_m.z() + tree.canopy_bottom_m, 0.03) << "tree " << i;
    EXPECT_EQ(world.trunk_first_triangle[i + 1] - world.trunk_first_triangle[i], 4 * kTrunkSides);
  }
}

}  // namespace
}  // namespace worlds
