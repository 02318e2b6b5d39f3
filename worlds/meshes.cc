// Trunk cylinders and porous canopy shells.
#include "worlds/meshes.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/units.h"

using glio::units::kPi;

namespace worlds {

namespace {

constexpr double kCanopyCellAzimuthM = 0.20;  // target cell width around the canopy
constexpr double kCanopyCellProfileM = 0.17;  // target cell height along the profile

int AddVertex(const Eigen::Vector3d& p, Mesh* mesh) {
  mesh->vertices.push_back(p.cast<float>());
  return static_cast<int>(mesh->vertices.size()) - 1;
}

// Arc length of a quarter ellipse with semi-axes a, b (Ramanujan).
double QuarterEllipseLength(double a, double b) {
  const double h = (a - b) * (a - b) / ((a + b) * (a + b));
  return 0.25 * kPi * (a + b) * (1.0 + 3.0 * h / (10.0 + std::sqrt(4.0 - 3.0 * h)));
}

}  // namespace

void AppendTrunk(const Tree& tree, Mesh* mesh) {
  const Eigen::Vector3d axis = tree.axis.normalized();
  const Eigen::Vector3d helper =
      std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e1 = axis.cross(helper).normalized();
  const Eigen::Vector3d e2 = axis.cross(e1);
  const double length = tree.trunk_height_m / axis.z() + kTrunkSinkM;
  const Eigen::Vector3d foot = tree.base_m - kTrunkSinkM * axis;
  const Eigen::Vector3d top = foot + length * axis;

  const int first = static_cast<int>(mesh->vertices.size());
  for (int i = 0; i < kTrunkSides; ++i) {
    const double a = 2.0 * kPi * i / kTrunkSides;
    const Eigen::Vector3d radial = tree.trunk_radius_m * (std::cos(a) * e1 + std::sin(a) * e2);
    AddVertex(foot + radial, mesh);
    AddVertex(top + radial, mesh);
  }
  const int foot_centre = AddVertex(foot, mesh);
  const int top_centre = AddVertex(top, mesh);
  // (e1, e2, axis) is right-handed, so increasing angle is counter-clockwise about the axis.
  for (int i = 0; i < kTrunkSides; ++i) {
    const int j = (i + 1) % kTrunkSides;
    const int b0 = first + 2 * i, t0 = b0 + 1;
    const int b1 = first + 2 * j, t1 = b1 + 1;
    mesh->triangles.emplace_back(b0, b1, t1);
    mesh->triangles.emplace_back(b0, t1, t0);
    mesh->triangles.emplace_back(top_centre, t0, t1);
    mesh->triangles.emplace_back(foot_centre, b1, b0);
  }
}

void AppendCanopy(const Tree& tree, double porosity, Rng& rng, Mesh* mesh) {
  const double p = std::clamp(porosity, 0.0, 1.0);
  const double leaf = 1.0 - std::sqrt(p);  // opaque fraction of each cell (per crossing)
  const double radius = tree.canopy_radius_m;
  const double height = tree.canopy_top_m - tree.canopy_bottom_m;
  const double h_low = tree.canopy_widest_frac * height;
  const double h_up = height - h_low;
  const double z_widest = tree.base_m.z() + tree.canopy_bottom_m + h_low;

  // Cell counts from the target cell size.
  const double profile = QuarterEllipseLength(radius, h_low) + QuarterEllipseLength(radius, h_up);
  const int n_az =
      std::clamp(static_cast<int>(std::lround(2.0 * kPi * radius / kCanopyCellAzimuthM)), 12, 48);
  const int n_th = std::clamp(static_cast<int>(std::lround(profile / kCanopyCellProfileM)), 8, 48);
  const double az0 = rng.Uniform(0.0, 2.0 * kPi);  // random seam, per tree

  // Ring radii/heights and azimuth directions, tabulated once per canopy.
  std::vector<double> ring_r(n_th + 1), ring_z(n_th + 1), az_cos(n_az + 1), az_sin(n_az + 1);
  for (int i = 0; i <= n_th; ++i) {
    const double theta = kPi * i / n_th;  // polar angle, 0 = bottom pole
    ring_r[i] = radius * std::sin(theta);
    ring_z[i] = z_widest - (2 * i <= n_th ? h_low : h_up) * std::cos(theta);
  }
  for (int j = 0; j <= n_az; ++j) {
    const double phi = az0 + 2.0 * kPi * j / n_az;
    az_cos[j] = std::cos(phi);
    az_sin[j] = std::sin(phi);
  }
  auto shell = [&](int i, int j) {
    return Eigen::Vector3d(tree.canopy_xy_m.x() + ring_r[i] * az_cos[j],
                           tree.canopy_xy_m.y() + ring_r[i] * az_sin[j], ring_z[i]);
  };
  for (int i = 0; i < n_th; ++i) {
    for (int j = 0; j < n_az; ++j) {
      // Drawn for every cell, also when no leaf is emitted, so the stream is the same for every
      // porosity (porosity 0 is then exactly the closed shell of the same cells).
      const double u0 = rng.Uniform();
      if (leaf <= 0.0) continue;
      const Eigen::Vector3d c00 = shell(i, j), c10 = shell(i, j + 1);
      const Eigen::Vector3d c01 = shell(i + 1, j), c11 = shell(i + 1, j + 1);
      // Bilinear map of the (planar, trapezoidal) cell, so leaves lie on its facet.
      auto cell = [&](double u, double v) {
        return ((1.0 - v) * ((1.0 - u) * c00 + u * c10) + v * ((1.0 - u) * c01 + u * c11)).eval();
      };
      // Leaf strip [u0, u0 + leaf) of the cell's full height, wrapped around the cell: every
      // point of the cell is covered with probability `leaf`, whatever its position, so the two
      // crossings of a line are independent.
      auto strip = [&](double ua, double ub) {
        const Eigen::Vector3d q[4] = {cell(ua, 0.0), cell(ub, 0.0), cell(ub, 1.0), cell(ua, 1.0)};
        const int v0 = static_cast<int>(mesh->vertices.size());
        for (const Eigen::Vector3d& corner : q) AddVertex(corner, mesh);
        // Outward normals: u runs counter-clockwise seen from above, v upwards.
        if ((q[1] - q[0]).cross(q[2] - q[0]).norm() > 1e-12) {
          mesh->triangles.emplace_back(v0, v0 + 1, v0 + 2);
        }
        if ((q[2] - q[0]).cross(q[3] - q[0]).norm() > 1e-12) {
          mesh->triangles.emplace_back(v0, v0 + 2, v0 + 3);
        }
      };
      if (leaf >= 1.0) {
        strip(0.0, 1.0);
      } else if (u0 + leaf <= 1.0) {
        strip(u0, u0 + leaf);
      } else {
        strip(u0, 1.0);
        strip(0.0, u0 + leaf - 1.0);
      }
    }
  }
}

}  // namespace worlds
