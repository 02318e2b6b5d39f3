// Terrain generation: random-phase plane waves (smooth, band-limited bumps) on a regular grid.
#include "worlds/terrain.h"

#include <algorithm>
#include <cmath>

#include "common/units.h"

using glio::units::kPi;

namespace worlds {

namespace {

struct Wave {
  double kx = 0.0;  // wave vector, rad/m
  double ky = 0.0;
  double phase_rad = 0.0;
};

}  // namespace

Heightfield GenerateTerrain(const TerrainConfig& config,
                            const Eigen::AlignedBox2d& bounds,
                            Rng& rng) {
  Heightfield field;
  field.resolution_m = config.resolution_m;
  field.x0_m = bounds.min().x();
  field.y0_m = bounds.min().y();
  const Eigen::Vector2d size = bounds.sizes();
  field.nx = static_cast<int>(std::ceil(size.x() / config.resolution_m - 1e-9)) + 1;
  field.ny = static_cast<int>(std::ceil(size.y() / config.resolution_m - 1e-9)) + 1;

  // Draw the waves first so the stream does not depend on the grid size.
  Wave waves[kTerrainWaves];
  for (Wave& w : waves) {
    const double direction = rng.Uniform(0.0, 2.0 * kPi);
    const double wavelength = config.wavelength_m * rng.Uniform(0.75, 1.35);
    const double k = 2.0 * kPi / wavelength;
    w.kx = k * std::cos(direction);
    w.ky = k * std::sin(direction);
    w.phase_rad = rng.Uniform(0.0, 2.0 * kPi);
  }

  // Separable evaluation: cos(a + b) = cos a cos b - sin a sin b, per wave.
  std::vector<double> bumps(static_cast<std::size_t>(field.nx) * field.ny, 0.0);
  std::vector<double> cx(field.nx), sx(field.nx);
  for (const Wave& w : waves) {
    for (int ix = 0; ix < field.nx; ++ix) {
      const double a = w.kx * (field.x0_m + ix * field.resolution_m) + w.phase_rad;
      cx[ix] = std::cos(a);
      sx[ix] = std::sin(a);
    }
    for (int iy = 0; iy < field.ny; ++iy) {
      const double b = w.ky * (field.y0_m + iy * field.resolution_m);
      const double cb = std::cos(b);
      const double sb = std::sin(b);
      double* row = &bumps[static_cast<std::size_t>(iy) * field.nx];
      for (int ix = 0; ix < field.nx; ++ix) row[ix] += cx[ix] * cb - sx[ix] * sb;
    }
  }

  // Normalise the peak to the configured amplitude, then add the slope.
  double peak = 0.0;
  for (double b : bumps) peak = std::max(peak, std::abs(b));
  const double scale = peak > 0.0 ? config.amplitude_m / peak : 0.0;
  const double grade = config.slope_pct / 100.0;
  field.z_m.resize(bumps.size());
  for (int iy = 0; iy < field.ny; ++iy) {
    for (int ix = 0; ix < field.nx; ++ix) {
      const std::size_t i = static_cast<std::size_t>(iy) * field.nx + ix;
      const double x = field.x0_m + ix * field.resolution_m;
      field.z_m[i] = static_cast<float>(scale * bumps[i] + grade * x);
    }
  }
  return field;
}

Mesh GroundMesh(const Heightfield& terrain) {
  Mesh mesh;
  mesh.vertices.reserve(terrain.z_m.size());
  for (int iy = 0; iy < terrain.ny; ++iy) {
    for (int ix = 0; ix < terrain.nx; ++ix) {
      mesh.vertices.emplace_back(static_cast<float>(terrain.x0_m + ix * terrain.resolution_m),
                                 static_cast<float>(terrain.y0_m + iy * terrain.resolution_m),
                                 terrain.z_m[static_cast<std::size_t>(iy) * terrain.nx + ix]);
    }
  }
  mesh.triangles.reserve(static_cast<std::size_t>(2) * std::max(0, terrain.nx - 1) *
                         std::max(0, terrain.ny - 1));
  for (int iy = 0; iy + 1 < terrain.ny; ++iy) {
    for (int ix = 0; ix + 1 < terrain.nx; ++ix) {
      const int v00 = iy * terrain.nx + ix;
      const int v10 = v00 + 1;
      const int v01 = v00 + terrain.nx;
      const int v11 = v01 + 1;
      // Split along the (ix, iy)-(ix + 1, iy + 1) diagonal, as Heightfield::HeightAt assumes.
      mesh.triangles.emplace_back(v00, v10, v11);
      mesh.triangles.emplace_back(v00, v11, v01);
    }
  }
  return mesh;
}

}  // namespace worlds
