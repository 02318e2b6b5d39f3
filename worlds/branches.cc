// Scaffold branches and leaders of volumetric crowns.
#include "worlds/branches.h"

#include <algorithm>
#include <cmath>

#include "common/units.h"
#include "worlds/foliage.h"

using glio::units::kDegToRad;
using glio::units::kPi;

namespace worlds {

namespace {

constexpr int kMaxBranches = 20;            // the key's upper bound: fixed draws per tree
constexpr double kLeaderHeightFrac = 0.85;  // leader top, fraction of the crown height
constexpr double kLeaderRadiusFrac = 0.6;   // leader radius, fraction of the trunk radius
constexpr double kBranchReach = 0.9;        // branch end, fraction of the way to the envelope

}  // namespace

void AppendCylinder(const Eigen::Vector3d& from,
                    const Eigen::Vector3d& to,
                    double radius_m,
                    Mesh* mesh) {
  const Eigen::Vector3d axis = (to - from).normalized();
  const Eigen::Vector3d helper =
      std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e1 = axis.cross(helper).normalized();
  const Eigen::Vector3d e2 = axis.cross(e1);
  const int first = static_cast<int>(mesh->vertices.size());
  for (int i = 0; i < kBranchSides; ++i) {
    const double a = 2.0 * kPi * i / kBranchSides;
    const Eigen::Vector3d radial = radius_m * (std::cos(a) * e1 + std::sin(a) * e2);
    mesh->vertices.push_back((from + radial).cast<float>());
    mesh->vertices.push_back((to + radial).cast<float>());
  }
  const int foot = static_cast<int>(mesh->vertices.size());
  mesh->vertices.push_back(from.cast<float>());
  mesh->vertices.push_back(to.cast<float>());
  const int top = foot + 1;
  for (int i = 0; i < kBranchSides; ++i) {
    const int j = (i + 1) % kBranchSides;
    const int b0 = first + 2 * i, t0 = b0 + 1, b1 = first + 2 * j, t1 = b1 + 1;
    mesh->triangles.emplace_back(b0, b1, t1);
    mesh->triangles.emplace_back(b0, t1, t0);
    mesh->triangles.emplace_back(top, t0, t1);
    mesh->triangles.emplace_back(foot, b1, b0);
  }
}

void AppendTreeWood(
    const Tree& tree, const Crown& crown, const FoliageConfig& config, Rng& rng, Mesh* mesh) {
  const Eigen::Vector3d axis_foot = crown.bottom_m;  // the trunk top, on the crown's axis
  if (config.leader) {
    AppendCylinder(axis_foot, axis_foot + Eigen::Vector3d(0, 0, kLeaderHeightFrac * crown.height_m),
                   kLeaderRadiusFrac * tree.trunk_radius_m, mesh);
  }
  const int span = config.scaffold_branches_max - config.scaffold_branches_min + 1;
  const int n =
      config.scaffold_branches_min + std::min(span - 1, static_cast<int>(rng.Uniform() * span));
  const double phase = rng.Uniform(0.0, 2.0 * kPi);
  const double z_lo = crown.bottom_m.z() + 0.02 * crown.height_m;
  const double z_hi = crown.bottom_m.z() + 0.8 * crown.height_m;
  for (int k = 0; k < kMaxBranches; ++k) {
    const double height = rng.Uniform(config.branch_low_m, config.branch_high_m);
    const double jitter = rng.Uniform(-0.3, 0.3);
    const double angle =
        rng.Uniform(config.branch_angle_min_deg, config.branch_angle_max_deg) * kDegToRad;
    if (k >= n) continue;
    const double z = std::clamp(tree.base_m.z() + height, z_lo, z_hi);
    const double azimuth = phase + 2.0 * kPi * k / n + jitter;
    const Eigen::Vector3d dir(std::sin(angle) * std::cos(azimuth),
                              std::sin(angle) * std::sin(azimuth), std::cos(angle));
    const Eigen::Vector3d from(axis_foot.x(), axis_foot.y(), z);
    double t0 = 0.0, t1 = 0.0;
    if (!CrownChord(crown, from, dir, &t0, &t1) || t1 <= config.branch_radius_m) continue;
    AppendCylinder(from, from + kBranchReach * t1 * dir, config.branch_radius_m, mesh);
  }
}

}  // namespace worlds
