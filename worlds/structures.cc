// Structure meshes: capped cylinders and boxes placed along the rows and in the headlands.
#include "worlds/structures.h"

#include <algorithm>
#include <cmath>

#include "common/units.h"
#include "worlds/layout.h"

using glio::units::kPi;

namespace worlds {
namespace {

constexpr int kPostSides = 10;
constexpr int kWireSides = 4;
constexpr double kBinHalfWidthM = 0.61;  // 1.22 m outside (structures_config.h)
constexpr double kBinHeightM = 0.78;
constexpr double kBinGapM = 0.3;  // between bins of a stack row

Eigen::Vector3d OnGround(const Heightfield& terrain, double x, double y) {
  return Eigen::Vector3d(x, y, terrain.HeightAt(x, y));
}

}  // namespace

void AppendCylinder(
    const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius_m, int sides, Mesh* mesh) {
  const Eigen::Vector3d axis = (b - a).normalized();
  const Eigen::Vector3d helper =
      std::abs(axis.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d u = axis.cross(helper).normalized();
  const Eigen::Vector3d w = axis.cross(u);
  const int base = static_cast<int>(mesh->vertices.size());
  for (const Eigen::Vector3d& end : {a, b}) {
    for (int k = 0; k < sides; ++k) {
      const double phi = 2.0 * kPi * k / sides;
      mesh->vertices.push_back(
          (end + radius_m * (std::cos(phi) * u + std::sin(phi) * w)).cast<float>());
    }
  }
  mesh->vertices.push_back(a.cast<float>());
  mesh->vertices.push_back(b.cast<float>());
  const int ca = base + 2 * sides, cb = ca + 1;
  for (int k = 0; k < sides; ++k) {
    const int k1 = (k + 1) % sides;
    const int a0 = base + k, a1 = base + k1, b0 = base + sides + k, b1 = base + sides + k1;
    mesh->triangles.emplace_back(a0, a1, b1);  // outward normals
    mesh->triangles.emplace_back(a0, b1, b0);
    mesh->triangles.emplace_back(ca, a1, a0);
    mesh->triangles.emplace_back(cb, b0, b1);
  }
}

void AppendBox(const Eigen::Vector3d& bottom_centre_m,
               const Eigen::Vector3d& half_m,
               double yaw_rad,
               Mesh* mesh) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).matrix();
  const int base = static_cast<int>(mesh->vertices.size());
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner((i & 1) ? half_m.x() : -half_m.x(),
                                 (i & 2) ? half_m.y() : -half_m.y(),
                                 (i & 4) ? 2.0 * half_m.z() : 0.0);
    mesh->vertices.push_back((bottom_centre_m + R * corner).cast<float>());
  }
  // Faces by corner bits (x = 1, y = 2, z = 4), counter-clockwise seen from outside.
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    mesh->triangles.emplace_back(base + f[0], base + f[1], base + f[2]);
    mesh->triangles.emplace_back(base + f[0], base + f[2], base + f[3]);
  }
}

std::vector<double> PostPositionsX(const WorldConfig& config, double spacing_m) {
  const int per_row =
      static_cast<int>(std::floor(config.row_length_m / config.tree_spacing_m + 1e-9)) + 1;
  const double x_first = 0.5 * (config.row_length_m - (per_row - 1) * config.tree_spacing_m);
  std::vector<double> xs;
  const int n = std::max(1, static_cast<int>(std::lround(config.row_length_m / spacing_m)));
  for (int k = 0; k <= n; ++k) {
    const double x = config.row_length_m * k / n;
    // Nearest midpoint between nominal trees j and j + 1, inside the row.
    const double j = std::round((x - x_first) / config.tree_spacing_m - 0.5);
    const double mid = x_first + (j + 0.5) * config.tree_spacing_m;
    xs.push_back(std::clamp(mid, x_first - 0.5 * config.tree_spacing_m,
                            x_first + (per_row - 0.5) * config.tree_spacing_m));
  }
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  return xs;
}

void BuildStructures(const WorldConfig& config, Rng& rng, World* world) {
  const Heightfield& terrain = world->terrain;
  Mesh* mesh = &world->structures;
  auto add = [&](StructureObject::Kind kind, const Eigen::Vector3d& base, double size) {
    world->structure_objects.push_back(StructureObject{kind, base, size});
  };
  if (config.trellis.enabled) {
    const TrellisConfig& t = config.trellis;
    const std::vector<double> xs = PostPositionsX(config, t.post_spacing_m);
    for (int row = 0; row < config.rows; ++row) {
      std::vector<Eigen::Vector3d> feet;
      for (std::size_t k = 0; k < xs.size(); ++k) {
        const bool end = k == 0 || k + 1 == xs.size();
        const double d = end ? t.end_post_diameter_m : t.post_diameter_m;
        const Eigen::Vector3d foot = OnGround(terrain, xs[k], RowY(config, row, xs[k]));
        AppendCylinder(foot - Eigen::Vector3d(0, 0, 0.05),
                       foot + Eigen::Vector3d(0, 0, t.post_height_m), 0.5 * d, kPostSides, mesh);
        add(StructureObject::Kind::kPost, foot, d);
        feet.push_back(foot);
      }
      // Straight wires between neighbouring posts at each height.
      for (int w = 0; w < t.wires; ++w) {
        const double h =
            t.wires == 1 ? t.top_wire_m
                         : t.bottom_wire_m + (t.top_wire_m - t.bottom_wire_m) * w / (t.wires - 1);
        for (std::size_t k = 0; k + 1 < feet.size(); ++k) {
          const Eigen::Vector3d a = feet[k] + Eigen::Vector3d(0, 0, h);
          const Eigen::Vector3d b = feet[k + 1] + Eigen::Vector3d(0, 0, h);
          AppendCylinder(a, b, 0.5 * t.wire_diameter_m, kWireSides, mesh);
          add(StructureObject::Kind::kWire, a, t.wire_diameter_m);
        }
      }
    }
  }
  if (config.hail_net.poles) {
    const HailNetConfig& h = config.hail_net;
    const int stride =
        std::max(1, static_cast<int>(std::lround(h.pole_spacing_m / config.row_spacing_m)));
    const std::vector<double> xs = PostPositionsX(config, h.pole_spacing_m);
    for (int row = 0; row < config.rows; row += stride) {
      for (double x : xs) {
        const Eigen::Vector3d foot = OnGround(terrain, x, RowY(config, row, x));
        AppendCylinder(foot - Eigen::Vector3d(0, 0, 0.05),
                       foot + Eigen::Vector3d(0, 0, h.pole_height_m), 0.5 * h.pole_diameter_m,
                       kPostSides, mesh);
        add(StructureObject::Kind::kPole, foot, h.pole_diameter_m);
      }
    }
  }
  // Headland objects stand in the outer 1.5 m of the headlands, beyond the turning robot
  // (Validate checks the room), spread across the rows' width.
  const double far_x = config.row_length_m + config.headland_m - 0.8;
  const double near_x = -config.headland_m + 0.8;
  const double y_lo = RowY(config, 0, 0.0), y_hi = RowY(config, config.rows - 1, 0.0);
  for (int b = 0; b < config.headland.bins; ++b) {
    const bool far = b % 2 == 0;
    const double slot = 2.0 * kBinHalfWidthM + kBinGapM;
    const double y = y_lo + std::fmod((b / 2) * slot + rng.Uniform(0.0, 0.2), y_hi - y_lo + 1e-9);
    const double x = far ? far_x : near_x;
    const Eigen::Vector3d bottom = OnGround(terrain, x, y);
    AppendBox(bottom, Eigen::Vector3d(kBinHalfWidthM, kBinHalfWidthM, 0.5 * kBinHeightM),
              rng.Uniform(-0.05, 0.05), mesh);
    add(StructureObject::Kind::kBin, bottom, 2.0 * kBinHalfWidthM);
  }
  if (config.headland.tractor) {
    // Parked across the far headland, its long side along y.
    const Eigen::Vector3d bottom = OnGround(terrain, far_x - 0.0, y_hi - 2.0);
    AppendBox(bottom + Eigen::Vector3d(0, 0, 0.3), Eigen::Vector3d(0.65, 1.8, 0.55), 0.0, mesh);
    AppendBox(bottom + Eigen::Vector3d(0, -0.9, 1.4), Eigen::Vector3d(0.6, 0.6, 0.5), 0.0, mesh);
    for (double side : {-1.0, 1.0}) {
      for (double y : {-1.2, 1.1}) {
        const double r = y < 0.0 ? 0.65 : 0.4;  // rear and front wheels
        const Eigen::Vector3d c = bottom + Eigen::Vector3d(side * 0.55, y, r);
        AppendCylinder(c - Eigen::Vector3d(side * 0.0, 0, 0),
                       c + Eigen::Vector3d(side * 0.35, 0, 0), r, 12, mesh);
      }
    }
    add(StructureObject::Kind::kTractor, bottom, 1.3);
  }
}

}  // namespace worlds
