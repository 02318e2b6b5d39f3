// Returns of the LiDAR from the leaf media (internal to SimulateSweep): the grass layer above a
// ground hit, the merging of a beam footprint's two sub-ray echoes into the detector's single
// return (mixed returns at crown edges), and the reflectivity behind a return's intensity.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "sim/embree_scene.h"

namespace sim {

// Grass over a ground hit: the ray ends on the terrain at t_ground_m after crossing the grass
// layer for height / |cos(incidence)| (the terrain is locally flat over the chord; capped at
// 20 m for grazing rays), walked in 0.1 m pieces (at most 64) of which only those over grass
// count; it is scattered where the grass metres reach its free path (draw of
// (foliage_seed, ray_id, kGrassMediumId)). Returns the new range (and *in_grass), or
// t_ground_m if the ray reaches the soil.
float GrassRange(const EmbreeScene& scene,
                 const Eigen::Vector3f& origin,
                 const Eigen::Vector3f& dir,
                 const Eigen::Vector3f& normal,
                 float t_ground_m,
                 std::uint64_t foliage_seed,
                 std::uint32_t ray_id,
                 bool* in_grass);

// One echo of a sub-ray: range (inf if none), surface geomID, incidence cosine, direction.
struct Echo {
  float range_m = 0.0f;
  unsigned geom = 0xFFFFFFFFu;  // RTC_INVALID_GEOMETRY_ID: no echo
  float cos_incidence = 1.0f;
  Eigen::Vector3f dir_lidar = Eigen::Vector3f::UnitX();
};

// The detector's single return of a footprint split between two equal-energy sub-ray echoes:
// echoes closer than separation_m merge into one pulse at their mean range (RS-Ruby Lite manual
// §7.1.1: returns closer than about 1 m are not resolved); farther apart, the nearer one is the
// stronger (received power falls as 1 / r^2) and is reported. A missing echo leaves the other.
Echo MergeEchoes(const Echo& primary, const Echo& secondary, float separation_m);

// Diffuse reflectivity at 905 nm of the surface of an Embree geometry (EmbreeScene::SurfaceOf),
// in [0, 1]: the intensity channel is proportional to it and to the incidence cosine.
float SurfaceReflectivity(unsigned geom_id);

}  // namespace sim
