// Packet ray casting of one LiDAR sweep (the model and its beam layouts: sim/lidar.cc).
//
// A sweep is cast in blocks of 16 columns: the directions of the block (with the beam
// divergence), one packet of 16 rays per beam, a second sub-ray where a footprint met a crown
// (mixed returns), then dropout, range noise and packing column by column. Every random draw
// comes from a counter-derived stream of its column, so the cloud is the same with any thread
// count.
#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "sim/foliage_medium.h"
#include "sim/lidar.h"
#include "sim/lidar_returns.h"
#include "sim/lidar_streams.h"

namespace sim {
namespace {

using sweep_streams::ColumnNoise;
using sweep_streams::Diverge;
using sweep_streams::kDivergenceSalt;
using sweep_streams::kFoliageSalt;
using sweep_streams::kMixedSalt;
using sweep_streams::SplitMix64;

// The intensity channel: the surface's reflectivity (sim/lidar_returns.h) at this scale.
constexpr float kIntensityScale = 255.0f;

// What every block of one sweep shares: the sensor poses at the column starts, the seeds, the
// scene and the configuration, and the slots the blocks write their hits into.
struct Sweep {
  Sweep(const LidarModel& m, const EmbreeScene& s) : model(m), scene(s) {}

  const LidarModel& model;
  const EmbreeScene& scene;
  double t_start_s = 0.0;
  int num_columns = 0;
  int num_beams = 0;
  std::size_t num_rays = 0;
  std::uint64_t sweep_seed = 0;
  std::uint64_t foliage_seed = 0;
  bool grass = false;
  bool moving = false;
  bool mixed = false;  // mixed returns need a footprint (divergence) and leaves to split it
  float min_range = 0.0f;
  float max_range = 0.0f;
  float sigma = 0.0f;
  float separation = 0.0f;
  double dropout = 0.0;
  double divergence = 0.0;
  RTCScene handle = nullptr;
  std::vector<Eigen::Matrix3f> R_world_lidar;  // per column
  std::vector<Eigen::Vector3f> p_world_lidar;  // per column, and the sweep end
  std::vector<float> beam_offset_frac;         // firing offset of each beam / column period
  // Hits of column c are packed at the start of its slot range [c * num_beams, ...).
  // Default-initialised scratch: only the packed hits are ever read.
  std::unique_ptr<Eigen::Vector3f[]> slot_points;
  std::unique_ptr<float[]> slot_intensity;
  std::unique_ptr<std::uint16_t[]> slot_ring;
  std::vector<int> column_hits;
};

// The sweep's seeds, configuration and sensor poses, on the caller's thread only.
void PrepareSweep(const LidarPoseFn& T_world_lidar_at, double t_start_s, Rng* rng, Sweep* s) {
  const LidarModel& model = s->model;
  const LidarConfig& cfg = model.config();
  s->t_start_s = t_start_s;
  s->num_columns = model.num_columns();
  s->num_beams = model.num_beams();
  s->num_rays = static_cast<std::size_t>(model.num_rays());
  s->sweep_seed = rng->NextU64();
  // Leaves flutter and footprints differ: the free paths are drawn anew every sweep.
  std::uint64_t foliage_state = s->sweep_seed ^ kFoliageSalt;
  s->foliage_seed = SplitMix64(&foliage_state);
  s->grass = s->scene.ground_cover().enabled;
  s->moving = s->scene.moving_trees();

  const int num_columns = s->num_columns;
  s->R_world_lidar.resize(static_cast<std::size_t>(num_columns));
  s->p_world_lidar.resize(static_cast<std::size_t>(num_columns) + 1);
  for (int c = 0; c <= num_columns; ++c) {
    const Eigen::Isometry3d T = T_world_lidar_at(t_start_s + c * model.column_period_s());
    if (c < num_columns) s->R_world_lidar[static_cast<std::size_t>(c)] = T.linear().cast<float>();
    s->p_world_lidar[static_cast<std::size_t>(c)] = T.translation().cast<float>();
  }
  s->beam_offset_frac.resize(static_cast<std::size_t>(s->num_beams));
  for (int b = 0; b < s->num_beams; ++b) {
    s->beam_offset_frac[static_cast<std::size_t>(b)] =
        static_cast<float>(model.preset().beams[static_cast<std::size_t>(b)].firing_offset_s /
                           model.column_period_s());
  }

  s->slot_points.reset(new Eigen::Vector3f[s->num_rays]);
  s->slot_intensity.reset(new float[s->num_rays]);
  s->slot_ring.reset(new std::uint16_t[s->num_rays]);
  s->column_hits.assign(static_cast<std::size_t>(num_columns), 0);

  s->min_range = static_cast<float>(cfg.min_range_m);
  s->max_range = static_cast<float>(cfg.max_range_m);
  s->sigma = static_cast<float>(cfg.range_noise_sigma_m);
  s->dropout = cfg.dropout_prob;
  s->divergence = cfg.beam_divergence_rad;
  s->handle = s->scene.handle();
  s->mixed = s->divergence > 0.0 && s->scene.volumetric();
  s->separation = static_cast<float>(cfg.return_separation_m);
}

// Packets of 16 rays: one beam over 16 consecutive columns, whose directions are a fraction of
// a degree apart in azimuth (coherent for every beam layout; a column's beams can span 30 deg
// of elevation). One caster per thread; it keeps the hits of a block of columns, then draws each
// column's noise in beam order from the column's own streams.
class BlockCaster {
 public:
  static constexpr int kBlockColumns = 16;

  explicit BlockCaster(Sweep* sweep) : s_(*sweep) {
    InitFoliageContext(FoliageContext::Mode::kSample, s_.foliage_seed, &foliage_);
    foliage_.context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    const std::size_t block_rays = static_cast<std::size_t>(kBlockColumns * s_.num_beams);
    dir_lidar_.resize(block_rays);  // [column in block][beam]
    hit_t_.resize(block_rays);
    cos_incidence_.resize(block_rays);
    hit_geom_.resize(block_rays);
    // Mixed returns: which rays met a crown (set by the crown callback), their second sub-ray.
    touched_.resize(s_.mixed ? block_rays : 0);
    dir2_.resize(s_.mixed ? block_rays : 0);
    foliage_.touched = s_.mixed ? touched_.data() : nullptr;
    foliage_.touched_size = static_cast<std::uint32_t>(touched_.size());
  }
  BlockCaster(const BlockCaster&) = delete;
  BlockCaster& operator=(const BlockCaster&) = delete;

  void Cast(int blk) {
    c0_ = blk * kBlockColumns;
    nc_ = std::min(kBlockColumns, s_.num_columns - c0_);
    Directions();
    if (s_.mixed) std::fill(touched_.begin(), touched_.end(), std::uint8_t{0});
    foliage_.touched_base = static_cast<std::uint32_t>(c0_ * s_.num_beams);
    CastPrimary();
    if (s_.mixed) CastSecondary();
    NoiseAndPack();
  }

 private:
  std::size_t Slot(int i, int b) const { return static_cast<std::size_t>(i * s_.num_beams + b); }

  // Directions first (the divergence stream of each column, in beam order).
  void Directions() {
    for (int i = 0; i < nc_; ++i) {
      const int c = c0_ + i;
      ColumnNoise spread(s_.sweep_seed ^ kDivergenceSalt, c);
      for (int b = 0; b < s_.num_beams; ++b) {
        Eigen::Vector3f d = s_.model.CastDirectionLidar(c, b);
        if (s_.divergence > 0.0) d = Diverge(d, s_.divergence, &spread);
        dir_lidar_[Slot(i, b)] = d;
      }
    }
  }

  // One packet per beam over the block's columns.
  void CastPrimary() {
    for (int b = 0; b < s_.num_beams; ++b) {
      ResetPacket();
      for (int i = 0; i < nc_; ++i) {
        const std::size_t k = Slot(i, b);
        FillLane(i, b, dir_lidar_[k], static_cast<unsigned>((c0_ + i) * s_.num_beams + b));
      }
      rtcIntersect16(valid_, s_.handle, &foliage_.context, &rh_);
      for (int i = 0; i < nc_; ++i) {
        const std::size_t k = Slot(i, b);
        const Echo e = ReadLane(i, dir_lidar_[k]);
        hit_geom_[k] = e.geom;
        hit_t_[k] = e.range_m;
        cos_incidence_[k] = e.cos_incidence;
      }
    }
  }

  // A second sub-ray of every footprint that met a crown (at most one more ray per beam: the
  // cost is bounded), drawn from its own divergence stream per column, with its own free paths
  // (ray ids offset by the sweep's ray count); its echo merges with the first.
  void CastSecondary() {
    for (int i = 0; i < nc_; ++i) {
      ColumnNoise spread(s_.sweep_seed ^ kMixedSalt, c0_ + i);
      for (int b = 0; b < s_.num_beams; ++b) {
        const std::size_t k = Slot(i, b);
        if (!touched_[k]) continue;
        dir2_[k] = Diverge(s_.model.CastDirectionLidar(c0_ + i, b), s_.divergence, &spread);
      }
    }
    for (int b = 0; b < s_.num_beams; ++b) {
      ResetPacket();
      int lanes = 0;
      for (int i = 0; i < nc_; ++i) {
        const std::size_t k = Slot(i, b);
        if (!touched_[k]) continue;
        const std::size_t id = s_.num_rays + static_cast<std::size_t>((c0_ + i) * s_.num_beams + b);
        FillLane(i, b, dir2_[k], static_cast<unsigned>(id));
        ++lanes;
      }
      if (lanes == 0) continue;
      rtcIntersect16(valid_, s_.handle, &foliage_.context, &rh_);
      for (int i = 0; i < nc_; ++i) {
        const std::size_t k = Slot(i, b);
        if (!touched_[k]) continue;
        Echo primary;
        primary.geom = hit_geom_[k];
        primary.range_m = hit_t_[k];
        primary.cos_incidence = cos_incidence_[k];
        primary.dir_lidar = dir_lidar_[k];
        const Echo e = MergeEchoes(primary, ReadLane(i, dir2_[k]), s_.separation);
        hit_geom_[k] = e.geom;
        hit_t_[k] = e.range_m;
        cos_incidence_[k] = e.cos_incidence;
        dir_lidar_[k] = e.dir_lidar;
      }
    }
  }

  // Dropout, range noise and packing, column by column in beam order.
  void NoiseAndPack() {
    const int num_beams = s_.num_beams;
    for (int i = 0; i < nc_; ++i) {
      const int c = c0_ + i;
      ColumnNoise noise(s_.sweep_seed, c);
      const std::size_t cs = static_cast<std::size_t>(c);
      std::size_t out = cs * static_cast<std::size_t>(num_beams);
      for (int b = 0; b < num_beams; ++b) {
        const std::size_t k = Slot(i, b);
        if (hit_geom_[k] == RTC_INVALID_GEOMETRY_ID) continue;
        if (s_.dropout > 0.0 && noise.Uniform() < s_.dropout) continue;
        const float range_m = hit_t_[k] + (s_.sigma > 0.0f ? s_.sigma * noise.Normal() : 0.0f);
        if (range_m < s_.min_range || range_m > s_.max_range) continue;
        s_.slot_points[out] = s_.model.ReportedPoint(c, b, range_m, dir_lidar_[k]);
        s_.slot_intensity[out] =
            kIntensityScale * SurfaceReflectivity(hit_geom_[k]) * cos_incidence_[k];
        s_.slot_ring[out] = static_cast<std::uint16_t>(b);
        ++out;
      }
      s_.column_hits[cs] = static_cast<int>(out - cs * static_cast<std::size_t>(num_beams));
    }
  }

  // One packet lane: ray (column c0 + i, beam b) along dir_l (LiDAR frame) with ray id.
  void FillLane(int i, int b, const Eigen::Vector3f& dir_l, unsigned id) {
    const int lane = i;
    const std::size_t cs = static_cast<std::size_t>(c0_ + i);
    const float frac = s_.beam_offset_frac[static_cast<std::size_t>(b)];
    const Eigen::Vector3f d = s_.R_world_lidar[cs] * dir_l;
    // The origin moves on within the column (firing offsets of the beams).
    const Eigen::Vector3f o =
        s_.p_world_lidar[cs] + frac * (s_.p_world_lidar[cs + 1] - s_.p_world_lidar[cs]);
    valid_[lane] = -1;
    rh_.ray.org_x[lane] = o.x();
    rh_.ray.org_y[lane] = o.y();
    rh_.ray.org_z[lane] = o.z();
    rh_.ray.dir_x[lane] = d.x();
    rh_.ray.dir_y[lane] = d.y();
    rh_.ray.dir_z[lane] = d.z();
    rh_.ray.tnear[lane] = 0.0f;
    rh_.ray.tfar[lane] = s_.max_range;
    rh_.ray.time[lane] =
        s_.moving ? s_.scene.TimeFraction(s_.t_start_s + s_.model.FiringTimeOffset(c0_ + i, b))
                  : 0.0f;
    rh_.ray.mask[lane] = 0xFFFFFFFFu;
    rh_.ray.id[lane] = id;
    rh_.ray.flags[lane] = 0;
    rh_.hit.instID[0][lane] = RTC_INVALID_GEOMETRY_ID;
  }

  // The echo of a lane after the intersection (grass above a ground hit).
  Echo ReadLane(int lane, const Eigen::Vector3f& dir_l) const {
    Echo e;
    e.geom = rh_.hit.geomID[lane];
    e.dir_lidar = dir_l;
    if (e.geom == RTC_INVALID_GEOMETRY_ID) return e;
    e.range_m = rh_.ray.tfar[lane];
    // Lambertian intensity: reflectivity times the cosine of the incidence angle.
    const Eigen::Vector3f ng(rh_.hit.Ng_x[lane], rh_.hit.Ng_y[lane], rh_.hit.Ng_z[lane]);
    const float ng_norm = ng.norm();
    const Eigen::Vector3f d(rh_.ray.dir_x[lane], rh_.ray.dir_y[lane], rh_.ray.dir_z[lane]);
    e.cos_incidence = ng_norm > 0.0f ? std::abs(ng.dot(d)) / ng_norm : 1.0f;
    if (s_.grass && e.geom == static_cast<unsigned>(EmbreeScene::Surface::kGround)) {
      const Eigen::Vector3f o(rh_.ray.org_x[lane], rh_.ray.org_y[lane], rh_.ray.org_z[lane]);
      bool in_grass = false;
      e.range_m =
          GrassRange(s_.scene, o, d, ng, e.range_m, s_.foliage_seed, rh_.ray.id[lane], &in_grass);
      if (in_grass) {
        e.geom = static_cast<unsigned>(EmbreeScene::Surface::kGrass);
        e.cos_incidence = 0.5f;  // mean |cos| of spherical leaves (G = 0.5)
      }
    }
    return e;
  }

  void ResetPacket() {
    for (int lane = 0; lane < 16; ++lane) {
      valid_[lane] = 0;
      rh_.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
    }
  }

  Sweep& s_;
  FoliageContext foliage_;
  alignas(64) RTCRayHit16 rh_;
  alignas(64) int valid_[16];
  int c0_ = 0;  // first column of the block
  int nc_ = 0;  // its number of columns
  std::vector<Eigen::Vector3f> dir_lidar_;
  std::vector<float> hit_t_;
  std::vector<float> cos_incidence_;
  std::vector<unsigned> hit_geom_;
  std::vector<std::uint8_t> touched_;
  std::vector<Eigen::Vector3f> dir2_;
};

// Packs the columns' hits in order (prefix sum, then a parallel copy).
fusion::PointCloud PackColumns(const Sweep& s) {
  const int num_columns = s.num_columns;
  const int num_beams = s.num_beams;
  std::vector<std::size_t> column_start(static_cast<std::size_t>(num_columns) + 1, 0);
  for (int c = 0; c < num_columns; ++c) {
    column_start[static_cast<std::size_t>(c) + 1] =
        column_start[static_cast<std::size_t>(c)] +
        static_cast<std::size_t>(s.column_hits[static_cast<std::size_t>(c)]);
  }
  fusion::PointCloud cloud;
  cloud.t_start_s = s.t_start_s;
  const std::size_t total = column_start.back();
  cloud.points_lidar.resize(total);
  cloud.time_offset_s.resize(total);
  cloud.ring.resize(total);
  cloud.intensity.resize(total);
  tbb::parallel_for(
      tbb::blocked_range<int>(0, num_columns, 64), [&](const tbb::blocked_range<int>& range) {
        for (int c = range.begin(); c != range.end(); ++c) {
          const std::size_t cs = static_cast<std::size_t>(c);
          const std::size_t src = cs * static_cast<std::size_t>(num_beams);
          const std::size_t dst = column_start[cs];
          const std::size_t n = column_start[cs + 1] - dst;
          for (std::size_t k = 0; k < n; ++k) {
            const std::uint16_t ring = s.slot_ring[src + k];
            cloud.points_lidar[dst + k] = s.slot_points[src + k];
            cloud.intensity[dst + k] = s.slot_intensity[src + k];
            cloud.ring[dst + k] = ring;
            cloud.time_offset_s[dst + k] = static_cast<float>(s.model.FiringTimeOffset(c, ring));
          }
        }
      });
  return cloud;
}

}  // namespace

fusion::PointCloud SimulateSweep(const LidarModel& model,
                                 const EmbreeScene& scene,
                                 const LidarPoseFn& T_world_lidar_at,
                                 double t_start_s,
                                 Rng* rng) {
  Sweep sweep(model, scene);
  PrepareSweep(T_world_lidar_at, t_start_s, rng, &sweep);
  const int num_blocks =
      (sweep.num_columns + BlockCaster::kBlockColumns - 1) / BlockCaster::kBlockColumns;
  tbb::parallel_for(tbb::blocked_range<int>(0, num_blocks, 1),
                    [&](const tbb::blocked_range<int>& range) {
                      BlockCaster caster(&sweep);
                      for (int blk = range.begin(); blk != range.end(); ++blk) caster.Cast(blk);
                    });
  return PackColumns(sweep);
}

}  // namespace sim
