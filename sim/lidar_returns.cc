// Grass-layer returns, the merging of sub-ray echoes and the surfaces' reflectivity.
#include "sim/lidar_returns.h"

#include <algorithm>
#include <cmath>

#include "sim/foliage_medium.h"

namespace sim {
namespace {

constexpr double kMaxGrassChord_m = 20.0;  // grazing rays
constexpr double kGrassStep_m = 0.1;       // resolution of the strip edges along a chord
constexpr int kMaxGrassPieces = 64;

// Diffuse reflectivity at 905 nm, used for the intensity channel (leaves are bright in the NIR).
constexpr float kReflectivityGround = 0.25f;
constexpr float kReflectivityTrunk = 0.35f;
constexpr float kReflectivityCanopy = 0.5f;
// Assumptions: grass is green leaves like the canopy; branches and structures (wooden posts)
// reflect like the trunks.
constexpr float kReflectivityGrass = 0.5f;

}  // namespace

float SurfaceReflectivity(unsigned geom_id) {
  switch (EmbreeScene::SurfaceOf(geom_id)) {
    case EmbreeScene::Surface::kGround:
      return kReflectivityGround;
    case EmbreeScene::Surface::kTrunk:
      return kReflectivityTrunk;
    case EmbreeScene::Surface::kCanopy:
      return kReflectivityCanopy;
    case EmbreeScene::Surface::kGrass:
      return kReflectivityGrass;
    case EmbreeScene::Surface::kBranch:
    case EmbreeScene::Surface::kStructure:
      return kReflectivityTrunk;
  }
  return kReflectivityGround;
}

float GrassRange(const EmbreeScene& scene,
                 const Eigen::Vector3f& origin,
                 const Eigen::Vector3f& dir,
                 const Eigen::Vector3f& normal,
                 float t_ground_m,
                 std::uint64_t foliage_seed,
                 std::uint32_t ray_id,
                 bool* in_grass) {
  *in_grass = false;
  const worlds::GroundCover& cover = scene.ground_cover();
  const float n_norm = normal.norm();
  const double cos_inc = n_norm > 0.0f ? std::abs(normal.dot(dir)) / n_norm : 1.0;
  const double chord = std::min(kMaxGrassChord_m, cover.height_m / std::max(cos_inc, 1e-6));
  const double t_in = std::max(0.0, static_cast<double>(t_ground_m) - chord);
  // Metres of grass the ray travels before it is scattered (Beer-Lambert draw).
  double need_m = FreePathM(DrawMedium(foliage_seed, ray_id, kGrassMediumId),
                            cover.g_function * cover.lad_m2pm3);
  // Walk the chord in pieces of at most kGrassStep_m (at most kMaxGrassPieces); only pieces
  // over grass (outside the herbicide strips) extinguish.
  const int pieces = std::clamp(static_cast<int>(std::ceil((t_ground_m - t_in) / kGrassStep_m)), 1,
                                kMaxGrassPieces);
  const double step = (t_ground_m - t_in) / pieces;
  for (int j = 0; j < pieces; ++j) {
    const double t_mid = t_in + (j + 0.5) * step;
    const Eigen::Vector3f p = origin + static_cast<float>(t_mid) * dir;
    if (!scene.HasGrassAt(p.x(), p.y())) continue;
    if (need_m < step) {
      *in_grass = true;
      return static_cast<float>(t_in + j * step + need_m);
    }
    need_m -= step;
  }
  return t_ground_m;
}

Echo MergeEchoes(const Echo& primary, const Echo& secondary, float separation_m) {
  constexpr unsigned kNone = 0xFFFFFFFFu;
  if (secondary.geom == kNone) return primary;
  if (primary.geom == kNone) return secondary;
  if (std::abs(primary.range_m - secondary.range_m) < separation_m) {
    Echo merged = primary;
    merged.range_m = 0.5f * (primary.range_m + secondary.range_m);
    return merged;
  }
  return secondary.range_m < primary.range_m ? secondary : primary;
}

}  // namespace sim
