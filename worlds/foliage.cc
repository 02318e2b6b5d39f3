// Crown envelopes: volumes, bounds, line chords and envelope meshes.
#include "worlds/foliage.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "common/units.h"

using glio::units::kPi;

namespace worlds {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Interval of t where a t^2 + b t + c <= 0: up to two pieces (a < 0 gives two unbounded ones).
int NonPositive(double a, double b, double c, double lo[2], double hi[2]) {
  constexpr double kTiny = 1e-14;
  if (std::abs(a) < kTiny) {
    if (std::abs(b) < kTiny) {
      if (c > 0.0) return 0;
      lo[0] = -kInf, hi[0] = kInf;
      return 1;
    }
    const double t = -c / b;
    if (b > 0.0)
      lo[0] = -kInf, hi[0] = t;
    else
      lo[0] = t, hi[0] = kInf;
    return 1;
  }
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) {
    if (a > 0.0) return 0;
    lo[0] = -kInf, hi[0] = kInf;
    return 1;
  }
  // Numerically stable roots.
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  double r0 = q / a, r1 = q != 0.0 ? c / q : r0;
  if (r0 > r1) std::swap(r0, r1);
  if (a > 0.0) {
    lo[0] = r0, hi[0] = r1;
    return 1;
  }
  lo[0] = -kInf, hi[0] = r0;
  lo[1] = r1, hi[1] = kInf;
  return 2;
}

// Restricts [*lo, *hi] to the t where z_lo <= oz + t dz <= z_hi.
bool ClipSlab(double oz, double dz, double z_lo, double z_hi, double* lo, double* hi) {
  if (std::abs(dz) < 1e-300) return oz >= z_lo && oz <= z_hi && *lo <= *hi;
  double a = (z_lo - oz) / dz, b = (z_hi - oz) / dz;
  if (a > b) std::swap(a, b);
  *lo = std::max(*lo, a);
  *hi = std::min(*hi, b);
  return *lo <= *hi;
}

// Adds the pieces of {t : a t^2 + b t + c <= 0, z in slab} to the running hull [*t0, *t1].
void AddPieces(double a,
               double b,
               double c,
               double oz,
               double dz,
               double z_lo,
               double z_hi,
               double* t0,
               double* t1) {
  double lo[2], hi[2];
  const int n = NonPositive(a, b, c, lo, hi);
  for (int i = 0; i < n; ++i) {
    if (!ClipSlab(oz, dz, z_lo, z_hi, &lo[i], &hi[i])) continue;
    *t0 = std::min(*t0, lo[i]);
    *t1 = std::max(*t1, hi[i]);
  }
}

// Half-ellipsoid of semi-axes (r, r, h) about centre, restricted to the slab [z_lo, z_hi].
void AddHalfEllipsoid(const Eigen::Vector3d& centre,
                      double r,
                      double h,
                      const Eigen::Vector3d& o,
                      const Eigen::Vector3d& d,
                      double z_lo,
                      double z_hi,
                      double* t0,
                      double* t1) {
  const Eigen::Vector3d os((o.x() - centre.x()) / r, (o.y() - centre.y()) / r,
                           (o.z() - centre.z()) / h);
  const Eigen::Vector3d ds(d.x() / r, d.y() / r, d.z() / h);
  AddPieces(ds.squaredNorm(), 2.0 * os.dot(ds), os.squaredNorm() - 1.0, o.z(), d.z(), z_lo, z_hi,
            t0, t1);
}

}  // namespace

std::vector<std::string> Validate(const FoliageConfig& c) {
  std::vector<std::string> errors;
  if (c.scaffold_branches_min > c.scaffold_branches_max) {
    errors.push_back(
        "world.foliage.scaffold_branches_min must be <= world.foliage.scaffold_branches_max");
  }
  if (c.branch_low_m > c.branch_high_m) {
    errors.push_back("world.foliage.branch_low_m must be <= world.foliage.branch_high_m");
  }
  if (c.branch_angle_min_deg > c.branch_angle_max_deg) {
    errors.push_back(
        "world.foliage.branch_angle_min_deg must be <= world.foliage.branch_angle_max_deg");
  }
  if (c.volumetric && c.lad_m2pm3 <= 0.0 && c.lai_m2pm2 <= 0.0) {
    std::ostringstream m;
    m << "world.foliage.lai_m2pm2 or world.foliage.lad_m2pm3 must be > 0 with volumetric foliage";
    errors.push_back(m.str());
  }
  return errors;
}

double CrownLeafAreaDensity(const WorldConfig& config) {
  const FoliageConfig& f = config.foliage;
  if (f.lad_m2pm3 > 0.0) return f.lad_m2pm3;
  Crown nominal;
  nominal.shape = ShapeOf(f);
  nominal.radius_m = config.canopy_radius_m;
  nominal.height_m = config.canopy_height_m;
  return f.lai_m2pm2 * config.row_spacing_m * config.tree_spacing_m / CrownVolume(nominal);
}

Crown MakeCrown(const Tree& tree, const WorldConfig& config, double lad_m2pm3) {
  Crown crown;
  crown.shape = ShapeOf(config.foliage);
  crown.bottom_m = Eigen::Vector3d(tree.canopy_xy_m.x(), tree.canopy_xy_m.y(),
                                   tree.base_m.z() + tree.canopy_bottom_m);
  crown.radius_m = tree.canopy_radius_m;
  crown.height_m = tree.canopy_top_m - tree.canopy_bottom_m;
  crown.widest_frac = tree.canopy_widest_frac;
  crown.lad_m2pm3 = lad_m2pm3;
  crown.g_function = config.foliage.g_function;
  return crown;
}

double CrownVolume(const Crown& c) {
  // Two half-ellipsoids: (2/3) pi r^2 (h_low + h_up); cone: (1/3) pi r^2 h.
  const double base = kPi * c.radius_m * c.radius_m * c.height_m;
  return c.shape == CrownShape::kCone ? base / 3.0 : 2.0 * base / 3.0;
}

double CrownRadiusAt(const Crown& c, double z_m) {
  const double u = z_m - c.bottom_m.z();
  if (u < 0.0 || u > c.height_m) return 0.0;
  if (c.shape == CrownShape::kCone) return c.radius_m * (1.0 - u / c.height_m);
  const double h_low = c.widest_frac * c.height_m;
  const double h_up = c.height_m - h_low;
  const double s = u < h_low ? (h_low - u) / h_low : (u - h_low) / h_up;
  return c.radius_m * std::sqrt(std::max(0.0, 1.0 - s * s));
}

Eigen::AlignedBox3d CrownBox(const Crown& c) {
  const Eigen::Vector3d r(c.radius_m, c.radius_m, 0.0);
  return Eigen::AlignedBox3d(c.bottom_m - r, c.bottom_m + r + Eigen::Vector3d(0, 0, c.height_m));
}

bool CrownChord(
    const Crown& c, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double* t0, double* t1) {
  double lo = kInf, hi = -kInf;
  const double z_bottom = c.bottom_m.z(), z_top = z_bottom + c.height_m;
  if (c.shape == CrownShape::kCone) {
    // Inside: (x - ax)^2 + (y - ay)^2 <= k^2 (z - z_top)^2 within the slab, k = r / h.
    const double k2 = std::pow(c.radius_m / c.height_m, 2);
    const Eigen::Vector3d p = o - Eigen::Vector3d(c.bottom_m.x(), c.bottom_m.y(), z_top);
    const double a = d.x() * d.x() + d.y() * d.y() - k2 * d.z() * d.z();
    const double b = 2.0 * (p.x() * d.x() + p.y() * d.y() - k2 * p.z() * d.z());
    const double cc = p.x() * p.x() + p.y() * p.y() - k2 * p.z() * p.z();
    AddPieces(a, b, cc, o.z(), d.z(), z_bottom, z_top, &lo, &hi);
  } else {
    const double h_low = c.widest_frac * c.height_m;
    const double z_widest = z_bottom + h_low;
    const Eigen::Vector3d centre(c.bottom_m.x(), c.bottom_m.y(), z_widest);
    AddHalfEllipsoid(centre, c.radius_m, h_low, o, d, z_bottom, z_widest, &lo, &hi);
    AddHalfEllipsoid(centre, c.radius_m, c.height_m - h_low, o, d, z_widest, z_top, &lo, &hi);
  }
  if (!(lo <= hi)) return false;
  *t0 = lo;
  *t1 = hi;
  return true;
}

void AppendCrownEnvelope(const Crown& c, Mesh* mesh) {
  // Rings of the surface of revolution from the bottom to the top, 24 segments around.
  constexpr int kRings = 16, kSegments = 24;
  const int first = static_cast<int>(mesh->vertices.size());
  const double z0 = c.bottom_m.z();
  for (int i = 0; i <= kRings; ++i) {
    // Cosine spacing puts more rings near the poles, where the ellipsoid profile turns.
    const double z = z0 + c.height_m * 0.5 * (1.0 - std::cos(kPi * i / kRings));
    const double r = (i == 0 || i == kRings) && c.shape == CrownShape::kEllipsoid
                         ? 0.0
                         : (i == 0 ? c.radius_m : CrownRadiusAt(c, z));
    for (int j = 0; j < kSegments; ++j) {
      const double phi = 2.0 * kPi * j / kSegments;
      mesh->vertices.emplace_back(
          Eigen::Vector3d(c.bottom_m.x() + r * std::cos(phi), c.bottom_m.y() + r * std::sin(phi), z)
              .cast<float>());
    }
  }
  for (int i = 0; i < kRings; ++i) {
    for (int j = 0; j < kSegments; ++j) {
      const int a = first + i * kSegments + j, b = first + i * kSegments + (j + 1) % kSegments;
      mesh->triangles.emplace_back(a, b, b + kSegments);
      mesh->triangles.emplace_back(a, b + kSegments, a + kSegments);
    }
  }
  if (c.shape == CrownShape::kCone) {
    // Base disk, facing down.
    const int centre = static_cast<int>(mesh->vertices.size());
    mesh->vertices.emplace_back(c.bottom_m.cast<float>());
    for (int j = 0; j < kSegments; ++j) {
      mesh->triangles.emplace_back(centre, first + (j + 1) % kSegments, first + j);
    }
  }
}

}  // namespace worlds
