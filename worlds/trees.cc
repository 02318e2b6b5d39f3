// Tree placement along the (optionally bowed) rows.
#include "worlds/trees.h"

#include <algorithm>
#include <cmath>

#include "common/units.h"
#include "worlds/layout.h"

using glio::units::kDegToRad;
using glio::units::kPi;

namespace worlds {

namespace {

// Multiplicative variation 1 + sigma * N(0, 1), clamped to +-2.5 sigma.
double Vary(Rng& rng, double sigma) { return 1.0 + sigma * std::clamp(rng.Normal(), -2.5, 2.5); }

}  // namespace

std::vector<Tree> PlaceTrees(const WorldConfig& config, const Heightfield& terrain, Rng& rng) {
  std::vector<Tree> trees;
  const int per_row =
      static_cast<int>(std::floor(config.row_length_m / config.tree_spacing_m + 1e-9)) + 1;
  const double x_first = 0.5 * (config.row_length_m - (per_row - 1) * config.tree_spacing_m);
  trees.reserve(static_cast<std::size_t>(per_row) * config.rows);

  for (int row = 0; row < config.rows; ++row) {
    for (int k = 0; k < per_row; ++k) {
      // Draw every number of a planting position even when the tree is missing, so the
      // missing probability does not shift the other trees' randomness.
      const bool missing = rng.Bernoulli(config.missing_tree_prob);
      const double jx = rng.Uniform(-1.0, 1.0) * config.position_jitter_m;
      const double jy = rng.Uniform(-1.0, 1.0) * config.position_jitter_m;
      const double trunk_radius = config.trunk_radius_m * Vary(rng, 0.12);
      const double trunk_height = config.trunk_height_m * Vary(rng, 0.08);
      const double canopy_radius = config.canopy_radius_m * Vary(rng, 0.08);
      const double canopy_height = config.canopy_height_m * Vary(rng, 0.06);
      const double lean = std::min(std::abs(rng.Normal(0.0, 1.5)), 4.0) * kDegToRad;
      const double lean_dir = rng.Uniform(0.0, 2.0 * kPi);
      if (missing) continue;

      Tree tree;
      tree.row = row;
      const double x = x_first + k * config.tree_spacing_m + jx;
      const double y = RowY(config, row, x) + jy;
      tree.base_m = Eigen::Vector3d(x, y, terrain.HeightAt(x, y));
      tree.axis = Eigen::Vector3d(std::sin(lean) * std::cos(lean_dir),
                                  std::sin(lean) * std::sin(lean_dir), std::cos(lean));
      tree.trunk_radius_m = std::min(trunk_radius, 0.5 * canopy_radius);
      tree.trunk_height_m = trunk_height;
      tree.canopy_radius_m = canopy_radius;
      tree.canopy_bottom_m = trunk_height;
      tree.canopy_top_m = trunk_height + canopy_height;
      // The canopy hangs on the trunk top: the leaning trunk reaches canopy_bottom_m height.
      const double trunk_length = trunk_height / tree.axis.z();
      tree.canopy_xy_m = tree.base_m.head<2>() + trunk_length * tree.axis.head<2>();
      trees.push_back(tree);
    }
  }
  return trees;
}

}  // namespace worlds
