// ISO 8608 roughness by harmonic superposition and Gaussian tyre ruts along the lanes.
#include "worlds/terrain_roughness.h"

#include <algorithm>
#include <cmath>

#include "common/units.h"
#include "worlds/layout.h"

using glio::units::kPi;

namespace worlds {

std::vector<RoughnessWave> DrawIso8608Waves(double gd_n0_m3, double max_cycles_per_m, Rng& rng) {
  std::vector<RoughnessWave> waves;
  const double n_lo = kIso8608MinCyclesPerM;
  const double n_hi = std::min(kIso8608MaxCyclesPerM, max_cycles_per_m);
  if (!(gd_n0_m3 > 0.0) || !(n_hi > n_lo)) return waves;
  // Log-spaced band edges; each wave sits at its band's geometric centre.
  const double ratio = std::pow(n_hi / n_lo, 1.0 / kRoughnessWaves);
  double edge = n_lo;
  for (int k = 0; k < kRoughnessWaves; ++k) {
    const double next = edge * ratio;
    const double n = std::sqrt(edge * next);
    // Integral of Gd over the band (exact for w = 2): gd_n0 n0^2 (1 / edge - 1 / next).
    const double band_var =
        gd_n0_m3 * kIso8608N0CyclesPerM * kIso8608N0CyclesPerM * (1.0 / edge - 1.0 / next);
    RoughnessWave w;
    w.amplitude_m = std::sqrt(2.0 * band_var);
    w.cycles_per_m = n;
    w.direction_rad = rng.Uniform(0.0, 2.0 * kPi);
    w.phase_rad = rng.Uniform(0.0, 2.0 * kPi);
    waves.push_back(w);
    edge = next;
  }
  return waves;
}

double Iso8608Variance(double gd_n0_m3, double max_cycles_per_m) {
  const double n_hi = std::min(kIso8608MaxCyclesPerM, max_cycles_per_m);
  if (!(n_hi > kIso8608MinCyclesPerM)) return 0.0;
  return gd_n0_m3 * kIso8608N0CyclesPerM * kIso8608N0CyclesPerM *
         (1.0 / kIso8608MinCyclesPerM - 1.0 / n_hi);
}

namespace {

void AddWaves(const std::vector<RoughnessWave>& waves, Heightfield* f) {
  std::vector<double> cx(static_cast<std::size_t>(f->nx)), sx(cx.size());
  for (const RoughnessWave& w : waves) {
    const double k = 2.0 * kPi * w.cycles_per_m;
    const double kx = k * std::cos(w.direction_rad);
    const double ky = k * std::sin(w.direction_rad);
    for (int ix = 0; ix < f->nx; ++ix) {
      const double a = kx * (f->x0_m + ix * f->resolution_m) + w.phase_rad;
      cx[static_cast<std::size_t>(ix)] = w.amplitude_m * std::cos(a);
      sx[static_cast<std::size_t>(ix)] = w.amplitude_m * std::sin(a);
    }
    for (int iy = 0; iy < f->ny; ++iy) {
      const double b = ky * (f->y0_m + iy * f->resolution_m);
      const double cb = std::cos(b), sb = std::sin(b);
      float* row = &f->z_m[static_cast<std::size_t>(iy) * static_cast<std::size_t>(f->nx)];
      for (int ix = 0; ix < f->nx; ++ix) {
        const auto i = static_cast<std::size_t>(ix);
        row[ix] += static_cast<float>(cx[i] * cb - sx[i] * sb);
      }
    }
  }
}

void AddRuts(const WorldConfig& config, Heightfield* f) {
  const TerrainConfig& t = config.terrain;
  // Gaussian cross-section with full width at half depth rut_width_m.
  const double sigma = t.rut_width_m / (2.0 * std::sqrt(2.0 * std::log(2.0)));
  const double reach = 4.0 * sigma;
  for (int iy = 0; iy < f->ny; ++iy) {
    const double y = f->y0_m + iy * f->resolution_m;
    for (int ix = 0; ix < f->nx; ++ix) {
      const double x = f->x0_m + ix * f->resolution_m;
      if (x < 0.0 || x > config.row_length_m) continue;
      double dz = 0.0;
      for (int lane = 0; lane + 1 < config.rows; ++lane) {
        const double centre = LaneCentreY(config, lane, x);
        for (double side : {-0.5, 0.5}) {
          const double d = y - (centre + side * t.rut_spacing_m);
          if (std::abs(d) < reach) dz -= t.rut_depth_m * std::exp(-0.5 * d * d / (sigma * sigma));
        }
      }
      f->z_m[static_cast<std::size_t>(iy) * static_cast<std::size_t>(f->nx) +
             static_cast<std::size_t>(ix)] += static_cast<float>(dz);
    }
  }
}

}  // namespace

void AddMicroRelief(const WorldConfig& config, Rng& rng, Heightfield* terrain) {
  const TerrainConfig& t = config.terrain;
  if (t.roughness_gd_n0_m3 > 0.0) {
    const double nyquist = 0.5 / terrain->resolution_m;
    AddWaves(DrawIso8608Waves(t.roughness_gd_n0_m3, nyquist, rng), terrain);
  }
  if (t.rut_depth_m > 0.0) AddRuts(config, terrain);
}

}  // namespace worlds
