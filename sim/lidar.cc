// Spinning LiDAR simulation: manufacturer beam layouts and packet ray casting of a sweep.
//
// Beam layouts (read from the public datasheets and driver calibration files, not copied):
// - Velodyne VLP-16: 16 lasers at -15..+15 deg in 2 deg steps, fired one after the other every
//   2.304 us in the interleaved order -15, +1, -13, +3, ...; firing cycle 55.296 us.
// - Velodyne HDL-32E: 32 lasers at -30.67..+10.67 deg in 4/3 deg steps, fired every 1.152 us in
//   the interleaved order (low half, high half alternating); firing cycle 46.08 us.
// - Ouster OS1-64 (gen 1, uniform beams): 64 beams over 33.2 deg, all fired at once, 1024 columns
//   at 10 Hz; the beams sit on four staggered columns of the detector, hence the per-beam
//   azimuth offsets of about +-1.06 and +-3.16 deg.
// - RoboSense RS-Ruby Plus (RSP128): 128 beams over -25..+15 deg, 0.1 deg spacing in the region
//   of interest around the horizon and coarser towards the edges, 55.56 us firing blocks
//   (1800 columns at 10 Hz, 0.2 deg). The exact per-unit angles come with each sensor's DIFOP
//   calibration packet; the layout here has the datasheet's structure: 64 beams from -4.0 to
//   +2.3 deg at 0.1 deg, 24 beams up to +15 deg and 40 down to -25 deg with linearly growing
//   spacing; lasers fire in 32 groups of four (rings r, r+32, r+64, r+96 together) spread over
//   the block, and the four laser dies have small azimuth offsets (+-0.4, +-1.2 deg).
#include "sim/lidar.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>

#include "common/units.h"
#include "sim/lidar_returns.h"

using glio::units::kDegToRad;
using glio::units::kPi;

namespace sim {
namespace {

// Diffuse reflectivity at 905 nm, used for the intensity channel (leaves are bright in the NIR).
constexpr float kReflectivityGround = 0.25f;
constexpr float kReflectivityTrunk = 0.35f;
constexpr float kReflectivityCanopy = 0.5f;
// Assumptions: grass is green leaves like the canopy; branches and structures (wooden posts)
// reflect like the trunks.
constexpr float kReflectivityGrass = 0.5f;
constexpr float kIntensityScale = 255.0f;

// Interleaved firing order of the Velodyne heads: even laser ids are the low half, odd ids the
// high half. Returns the laser id of the ring (elevation order).
int VelodyneLaserId(int ring, int num_beams) {
  const int half = num_beams / 2;
  return ring < half ? 2 * ring : 2 * (ring - half) + 1;
}

LidarPreset MakeVlp16() {
  LidarPreset p;
  p.name = "vlp16";
  p.block_period_s = 55.296e-6;
  for (int ring = 0; ring < 16; ++ring) {
    LidarBeam b;
    b.elevation_rad = (-15.0 + 2.0 * ring) * kDegToRad;
    b.firing_offset_s = 2.304e-6 * VelodyneLaserId(ring, 16);
    p.beams.push_back(b);
  }
  return p;
}

LidarPreset MakeHdl32() {
  LidarPreset p;
  p.name = "hdl32";
  p.block_period_s = 46.08e-6;
  for (int ring = 0; ring < 32; ++ring) {
    LidarBeam b;
    b.elevation_rad = (-30.67 + (4.0 / 3.0) * ring) * kDegToRad;
    b.firing_offset_s = 1.152e-6 * VelodyneLaserId(ring, 32);
    p.beams.push_back(b);
  }
  return p;
}

LidarPreset MakeOs1_64() {
  LidarPreset p;
  p.name = "os1_64";
  p.block_period_s = 1.0 / (1024.0 * 10.0);
  const double half_fov_deg = 16.6;
  const double az_deg[4] = {-3.164, -1.055, 1.055, 3.164};
  for (int ring = 0; ring < 64; ++ring) {
    LidarBeam b;
    b.elevation_rad = (-half_fov_deg + 2.0 * half_fov_deg * ring / 63.0) * kDegToRad;
    b.azimuth_offset_rad = az_deg[ring % 4] * kDegToRad;
    p.beams.push_back(b);
  }
  return p;
}

LidarPreset MakeRubyPlus128() {
  LidarPreset p;
  p.name = "rs_ruby_plus_128";
  p.block_period_s = 55.56e-6;
  // Region of interest: 64 beams, -4.0 .. +2.3 deg at 0.1 deg.
  constexpr int kRoi = 64, kUp = 24, kDown = 40;
  constexpr double kRoiLow = -4.0, kStep = 0.1, kTop = 15.0, kBottom = -25.0;
  const double roi_high = kRoiLow + kStep * (kRoi - 1);
  std::vector<double> el_deg;
  // Below the ROI: spacing kStep + k * a_down, k = 1..kDown, ending exactly at kBottom.
  const double a_down = ((kRoiLow - kBottom) - kStep * kDown) / (kDown * (kDown + 1) / 2.0);
  double e = kRoiLow;
  std::vector<double> below;
  for (int k = 1; k <= kDown; ++k) {
    e -= kStep + k * a_down;
    below.push_back(e);
  }
  el_deg.assign(below.rbegin(), below.rend());
  for (int k = 0; k < kRoi; ++k) el_deg.push_back(kRoiLow + kStep * k);
  const double a_up = ((kTop - roi_high) - kStep * kUp) / (kUp * (kUp + 1) / 2.0);
  e = roi_high;
  for (int k = 1; k <= kUp; ++k) {
    e += kStep + k * a_up;
    el_deg.push_back(e);
  }
  const double die_az_deg[4] = {-1.2, -0.4, 0.4, 1.2};
  const double group_period_s = 1.73e-6;  // 32 groups within the 55.56 us block
  for (int ring = 0; ring < 128; ++ring) {
    LidarBeam b;
    b.elevation_rad = el_deg[static_cast<std::size_t>(ring)] * kDegToRad;
    b.azimuth_offset_rad = die_az_deg[ring / 32] * kDegToRad;
    b.firing_offset_s = group_period_s * (ring % 32);
    p.beams.push_back(b);
  }
  return p;
}

// splitmix64 (Steele, Lea, Flood 2014): a small counter-based generator, cheap to seed per column
// so each column draws its own noise independent of the thread that casts it.
std::uint64_t SplitMix64(std::uint64_t* state) {
  std::uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Salt of the per-column stream of the beam-divergence draws (the range noise and dropout use
// the unsalted stream), and of the sweep's foliage seed (free paths in crowns and grass).
constexpr std::uint64_t kDivergenceSalt = 0x6A09E667F3BCC908ull;
constexpr std::uint64_t kFoliageSalt = 0xBB67AE8584CAA73Bull;
constexpr std::uint64_t kMixedSalt = 0x3C6EF372FE94F82Bull;  // second sub-rays' directions

class ColumnNoise {
 public:
  ColumnNoise(std::uint64_t sweep_seed, int column) {
    state_ = sweep_seed ^ (0xD1B54A32D192ED03ull * static_cast<std::uint64_t>(column + 1));
    SplitMix64(&state_);
  }
  double Uniform() { return static_cast<double>(SplitMix64(&state_) >> 11) * 0x1.0p-53; }
  // Box-Muller in single precision, both outputs used: a quarter of the cost of the polar
  // method in double, and the range noise is stored as float anyway. u1 has 32 bits, so the
  // tails reach 6.6 sigma.
  float Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const std::uint64_t bits = SplitMix64(&state_);
    const float u1 = (static_cast<float>(bits >> 32) + 1.0f) * 0x1.0p-32f;  // (0, 1]
    const float u2 = static_cast<float>(bits & 0xFFFFFFu) * 0x1.0p-24f;     // [0, 1)
    const float r = std::sqrt(-2.0f * std::log(u1));
    const float theta = 6.28318530717958647f * u2;
    spare_ = r * std::sin(theta);
    has_spare_ = true;
    return r * std::cos(theta);
  }

 private:
  std::uint64_t state_ = 0;
  float spare_ = 0.0f;
  bool has_spare_ = false;
};

float Reflectivity(unsigned geom_id) {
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

// A beam direction spread over the divergence cone: Gaussian footprint whose 1/e^2 full angle is
// the configured divergence (sigma = divergence / 4).
Eigen::Vector3f Diverge(const Eigen::Vector3f& d, double divergence_rad, ColumnNoise* noise) {
  const Eigen::Vector3f helper =
      std::abs(d.z()) < 0.9f ? Eigen::Vector3f::UnitZ() : Eigen::Vector3f::UnitX();
  const Eigen::Vector3f u = d.cross(helper).normalized();
  const Eigen::Vector3f w = d.cross(u);
  const float sigma = static_cast<float>(divergence_rad / 4.0);
  const float a = sigma * noise->Normal();
  const float b = sigma * noise->Normal();
  return (d + a * u + b * w).normalized();
}

}  // namespace

std::vector<std::string> Validate(const LidarConfig& c) {
  std::vector<std::string> errors;
  if (c.preset != "rs_ruby_plus_128" && c.preset != "vlp16" && c.preset != "os1_64" &&
      c.preset != "hdl32") {
    errors.push_back("lidar.preset: unknown preset '" + c.preset +
                     "' (expected rs_ruby_plus_128, vlp16, os1_64 or hdl32)");
  }
  if (!(c.rate_hz >= 10.0 && c.rate_hz <= 20.0)) {
    errors.push_back("lidar.rate_hz must be in [10, 20] (got " + std::to_string(c.rate_hz) + ")");
  }
  if (!(c.max_range_m > c.min_range_m)) {
    errors.push_back("lidar.max_range_m must be > lidar.min_range_m (got " +
                     std::to_string(c.max_range_m) + " <= " + std::to_string(c.min_range_m) + ")");
  }
  if (!(c.min_range_m >= 0.0)) errors.push_back("lidar.min_range_m must be >= 0");
  if (!(c.range_noise_sigma_m >= 0.0)) errors.push_back("lidar.range_noise_sigma_m must be >= 0");
  if (!(c.dropout_prob >= 0.0 && c.dropout_prob < 1.0)) {
    errors.push_back("lidar.dropout_prob must be in [0, 1) (got " + std::to_string(c.dropout_prob) +
                     ")");
  }
  if (!(c.beam_divergence_rad >= 0.0)) errors.push_back("lidar.beam_divergence_rad must be >= 0");
  return errors;
}

LidarPreset MakeLidarPreset(const std::string& name) {
  if (name == "rs_ruby_plus_128") return MakeRubyPlus128();
  if (name == "vlp16") return MakeVlp16();
  if (name == "hdl32") return MakeHdl32();
  if (name == "os1_64") return MakeOs1_64();
  throw std::invalid_argument("unknown LiDAR preset '" + name + "'");
}

LidarBeamErrors DrawLidarBeamErrors(const LidarCalibrationError& config, int num_beams, Rng* rng) {
  LidarBeamErrors e;
  for (int b = 0; b < num_beams; ++b) {
    // Three draws per beam in a fixed order, whatever the sigmas are.
    const double de = rng->Normal(), da = rng->Normal(), dr = rng->Normal();
    e.elevation_rad.push_back(config.elevation_sigma_deg * kDegToRad * de);
    e.azimuth_rad.push_back(config.azimuth_sigma_deg * kDegToRad * da);
    e.range_bias_m.push_back(config.range_bias_sigma_m * dr);
  }
  return e;
}

LidarModel::LidarModel(const LidarConfig& config, Rng* calibration_rng) : config_(config) {
  const std::vector<std::string> errors = Validate(config);
  if (!errors.empty()) throw std::invalid_argument(errors.front());
  preset_ = MakeLidarPreset(config.preset);
  // Columns scale with the spin rate: the firing blocks keep their period.
  num_columns_ =
      std::max(1, static_cast<int>(std::lround(1.0 / (config.rate_hz * preset_.block_period_s))));
  column_period_s_ = 1.0 / (config.rate_hz * num_columns_);
  const int num_b = num_beams();
  const LidarCalibrationError& cal = config.calibration;
  calibrated_ =
      cal.elevation_sigma_deg > 0.0 || cal.azimuth_sigma_deg > 0.0 || cal.range_bias_sigma_m > 0.0;
  if (calibrated_) {
    if (calibration_rng == nullptr) {
      throw std::invalid_argument("lidar.calibration: errors configured but no calibration seed");
    }
    beam_errors_ = DrawLidarBeamErrors(cal, num_b, calibration_rng);
    for (double r : beam_errors_.range_bias_m) range_bias_m_.push_back(static_cast<float>(r));
    cast_directions_lidar_.resize(static_cast<std::size_t>(num_columns_ * num_b));
  }
  directions_lidar_.resize(static_cast<std::size_t>(num_columns_ * num_b));
  const double omega_radps = 2.0 * kPi * config.rate_hz;
  const auto direction = [](double elevation_rad, double yaw_rad) -> Eigen::Vector3f {
    const double ce = std::cos(elevation_rad);
    const Eigen::Vector3d d(ce * std::cos(yaw_rad), ce * std::sin(yaw_rad),
                            std::sin(elevation_rad));
    return d.cast<float>();
  };
  for (int c = 0; c < num_columns_; ++c) {
    for (int b = 0; b < num_b; ++b) {
      const std::size_t k = static_cast<std::size_t>(c * num_b + b);
      const LidarBeam& beam = preset_.beams[static_cast<std::size_t>(b)];
      // Clockwise spin from yaw pi (see header).
      const double yaw = kPi - omega_radps * FiringTimeOffset(c, b) + beam.azimuth_offset_rad;
      directions_lidar_[k] = direction(beam.elevation_rad, yaw);
      if (calibrated_) {
        const std::size_t bs = static_cast<std::size_t>(b);
        cast_directions_lidar_[k] = direction(beam.elevation_rad + beam_errors_.elevation_rad[bs],
                                              yaw + beam_errors_.azimuth_rad[bs]);
      }
    }
  }
}

double LidarModel::DriverStamp(double t_start_s) const {
  return config_.stamp == LidarStamp::kStart ? t_start_s : t_start_s + sweep_period_s();
}

fusion::PointCloud SimulateSweep(const LidarModel& model,
                                 const EmbreeScene& scene,
                                 const LidarPoseFn& T_world_lidar_at,
                                 double t_start_s,
                                 Rng* rng) {
  const LidarConfig& cfg = model.config();
  const int num_columns = model.num_columns();
  const int num_beams = model.num_beams();
  const std::size_t num_rays = static_cast<std::size_t>(model.num_rays());
  const std::uint64_t sweep_seed = rng->NextU64();
  // Leaves flutter and footprints differ: the free paths are drawn anew every sweep.
  std::uint64_t foliage_state = sweep_seed ^ kFoliageSalt;
  const std::uint64_t foliage_seed = SplitMix64(&foliage_state);
  const bool grass = scene.ground_cover().enabled;
  const bool moving = scene.moving_trees();

  // Sensor poses at every column start and at the sweep end, from the caller's thread only.
  std::vector<Eigen::Matrix3f> R_world_lidar(static_cast<std::size_t>(num_columns));
  std::vector<Eigen::Vector3f> p_world_lidar(static_cast<std::size_t>(num_columns) + 1);
  for (int c = 0; c <= num_columns; ++c) {
    const Eigen::Isometry3d T = T_world_lidar_at(t_start_s + c * model.column_period_s());
    if (c < num_columns) R_world_lidar[static_cast<std::size_t>(c)] = T.linear().cast<float>();
    p_world_lidar[static_cast<std::size_t>(c)] = T.translation().cast<float>();
  }

  std::vector<float> beam_offset_frac(static_cast<std::size_t>(num_beams));
  for (int b = 0; b < num_beams; ++b) {
    beam_offset_frac[static_cast<std::size_t>(b)] =
        static_cast<float>(model.preset().beams[static_cast<std::size_t>(b)].firing_offset_s /
                           model.column_period_s());
  }

  // Hits of column c are packed at the start of its slot range [c * num_beams, ...).
  // Default-initialised scratch: only the packed hits are ever read.
  std::unique_ptr<Eigen::Vector3f[]> slot_points(new Eigen::Vector3f[num_rays]);
  std::unique_ptr<float[]> slot_intensity(new float[num_rays]);
  std::unique_ptr<std::uint16_t[]> slot_ring(new std::uint16_t[num_rays]);
  std::vector<int> column_hits(static_cast<std::size_t>(num_columns), 0);

  const float min_range = static_cast<float>(cfg.min_range_m);
  const float max_range = static_cast<float>(cfg.max_range_m);
  const float sigma = static_cast<float>(cfg.range_noise_sigma_m);
  const double dropout = cfg.dropout_prob;
  const double divergence = cfg.beam_divergence_rad;
  const RTCScene handle = scene.handle();
  // Mixed returns need a footprint (divergence) and leaves to split it.
  const bool mixed = divergence > 0.0 && scene.volumetric();
  const float separation = static_cast<float>(cfg.return_separation_m);

  // Packets of 16 rays: one beam over 16 consecutive columns, whose directions are a fraction of
  // a degree apart in azimuth (coherent for every beam layout; a column's beams can span 30 deg
  // of elevation). The hits of a block of columns are kept, then each column's noise is drawn in
  // beam order from its own counter-derived streams (the same result with any thread count).
  constexpr int kBlockColumns = 16;
  const int num_blocks = (num_columns + kBlockColumns - 1) / kBlockColumns;
  tbb::parallel_for(
      tbb::blocked_range<int>(0, num_blocks, 1), [&](const tbb::blocked_range<int>& range) {
        FoliageContext foliage;
        InitFoliageContext(FoliageContext::Mode::kSample, foliage_seed, &foliage);
        foliage.context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        alignas(64) RTCRayHit16 rh;
        alignas(64) int valid[16];
        const std::size_t block_rays = static_cast<std::size_t>(kBlockColumns * num_beams);
        std::vector<Eigen::Vector3f> dir_lidar(block_rays);  // [column in block][beam]
        std::vector<float> hit_t(block_rays);
        std::vector<float> cos_incidence(block_rays);
        std::vector<unsigned> hit_geom(block_rays);
        // Mixed returns: which rays met a crown (set by the crown callback), their second sub-ray.
        std::vector<std::uint8_t> touched(mixed ? block_rays : 0);
        std::vector<Eigen::Vector3f> dir2(mixed ? block_rays : 0);
        foliage.touched = mixed ? touched.data() : nullptr;
        foliage.touched_size = static_cast<std::uint32_t>(touched.size());
        for (int blk = range.begin(); blk != range.end(); ++blk) {
          const int c0 = blk * kBlockColumns;
          const int nc = std::min(kBlockColumns, num_columns - c0);
          // Directions first (the divergence stream of each column, in beam order).
          for (int i = 0; i < nc; ++i) {
            const int c = c0 + i;
            ColumnNoise spread(sweep_seed ^ kDivergenceSalt, c);
            for (int b = 0; b < num_beams; ++b) {
              Eigen::Vector3f d = model.CastDirectionLidar(c, b);
              if (divergence > 0.0) d = Diverge(d, divergence, &spread);
              dir_lidar[static_cast<std::size_t>(i * num_beams + b)] = d;
            }
          }
          // One packet lane: ray (column c0 + i, beam b) along dir_l (LiDAR frame) with ray id.
          auto fill_lane = [&](int lane, int i, int b, const Eigen::Vector3f& dir_l, unsigned id) {
            const std::size_t cs = static_cast<std::size_t>(c0 + i);
            const float frac = beam_offset_frac[static_cast<std::size_t>(b)];
            const Eigen::Vector3f d = R_world_lidar[cs] * dir_l;
            // The origin moves on within the column (firing offsets of the beams).
            const Eigen::Vector3f o =
                p_world_lidar[cs] + frac * (p_world_lidar[cs + 1] - p_world_lidar[cs]);
            valid[lane] = -1;
            rh.ray.org_x[lane] = o.x();
            rh.ray.org_y[lane] = o.y();
            rh.ray.org_z[lane] = o.z();
            rh.ray.dir_x[lane] = d.x();
            rh.ray.dir_y[lane] = d.y();
            rh.ray.dir_z[lane] = d.z();
            rh.ray.tnear[lane] = 0.0f;
            rh.ray.tfar[lane] = max_range;
            rh.ray.time[lane] =
                moving ? scene.TimeFraction(t_start_s + model.FiringTimeOffset(c0 + i, b)) : 0.0f;
            rh.ray.mask[lane] = 0xFFFFFFFFu;
            rh.ray.id[lane] = id;
            rh.ray.flags[lane] = 0;
            rh.hit.instID[0][lane] = RTC_INVALID_GEOMETRY_ID;
          };
          // The echo of a lane after the intersection (grass above a ground hit).
          auto read_lane = [&](int lane, const Eigen::Vector3f& dir_l) {
            Echo e;
            e.geom = rh.hit.geomID[lane];
            e.dir_lidar = dir_l;
            if (e.geom == RTC_INVALID_GEOMETRY_ID) return e;
            e.range_m = rh.ray.tfar[lane];
            // Lambertian intensity: reflectivity times the cosine of the incidence angle.
            const Eigen::Vector3f ng(rh.hit.Ng_x[lane], rh.hit.Ng_y[lane], rh.hit.Ng_z[lane]);
            const float ng_norm = ng.norm();
            const Eigen::Vector3f d(rh.ray.dir_x[lane], rh.ray.dir_y[lane], rh.ray.dir_z[lane]);
            e.cos_incidence = ng_norm > 0.0f ? std::abs(ng.dot(d)) / ng_norm : 1.0f;
            if (grass && e.geom == static_cast<unsigned>(EmbreeScene::Surface::kGround)) {
              const Eigen::Vector3f o(rh.ray.org_x[lane], rh.ray.org_y[lane], rh.ray.org_z[lane]);
              bool in_grass = false;
              e.range_m =
                  GrassRange(scene, o, d, ng, e.range_m, foliage_seed, rh.ray.id[lane], &in_grass);
              if (in_grass) {
                e.geom = static_cast<unsigned>(EmbreeScene::Surface::kGrass);
                e.cos_incidence = 0.5f;  // mean |cos| of spherical leaves (G = 0.5)
              }
            }
            return e;
          };
          auto reset_packet = [&] {
            for (int lane = 0; lane < 16; ++lane) {
              valid[lane] = 0;
              rh.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
            }
          };
          if (mixed) std::fill(touched.begin(), touched.end(), std::uint8_t{0});
          foliage.touched_base = static_cast<std::uint32_t>(c0 * num_beams);
          for (int b = 0; b < num_beams; ++b) {
            reset_packet();
            for (int i = 0; i < nc; ++i) {
              const std::size_t k = static_cast<std::size_t>(i * num_beams + b);
              fill_lane(i, i, b, dir_lidar[k], static_cast<unsigned>((c0 + i) * num_beams + b));
            }
            rtcIntersect16(valid, handle, &foliage.context, &rh);
            for (int i = 0; i < nc; ++i) {
              const std::size_t k = static_cast<std::size_t>(i * num_beams + b);
              const Echo e = read_lane(i, dir_lidar[k]);
              hit_geom[k] = e.geom;
              hit_t[k] = e.range_m;
              cos_incidence[k] = e.cos_incidence;
            }
          }
          if (mixed) {
            // A second sub-ray of every footprint that met a crown (at most one more ray per
            // beam: the cost is bounded), drawn from its own divergence stream per column, with
            // its own free paths (ray ids offset by the sweep's ray count).
            for (int i = 0; i < nc; ++i) {
              ColumnNoise spread(sweep_seed ^ kMixedSalt, c0 + i);
              for (int b = 0; b < num_beams; ++b) {
                const std::size_t k = static_cast<std::size_t>(i * num_beams + b);
                if (!touched[k]) continue;
                dir2[k] = Diverge(model.CastDirectionLidar(c0 + i, b), divergence, &spread);
              }
            }
            for (int b = 0; b < num_beams; ++b) {
              reset_packet();
              int lanes = 0;
              for (int i = 0; i < nc; ++i) {
                const std::size_t k = static_cast<std::size_t>(i * num_beams + b);
                if (!touched[k]) continue;
                const std::size_t id =
                    num_rays + static_cast<std::size_t>((c0 + i) * num_beams + b);
                fill_lane(i, i, b, dir2[k], static_cast<unsigned>(id));
                ++lanes;
              }
              if (lanes == 0) continue;
              rtcIntersect16(valid, handle, &foliage.context, &rh);
              for (int i = 0; i < nc; ++i) {
                const std::size_t k = static_cast<std::size_t>(i * num_beams + b);
                if (!touched[k]) continue;
                Echo primary;
                primary.geom = hit_geom[k];
                primary.range_m = hit_t[k];
                primary.cos_incidence = cos_incidence[k];
                primary.dir_lidar = dir_lidar[k];
                const Echo e = MergeEchoes(primary, read_lane(i, dir2[k]), separation);
                hit_geom[k] = e.geom;
                hit_t[k] = e.range_m;
                cos_incidence[k] = e.cos_incidence;
                dir_lidar[k] = e.dir_lidar;
              }
            }
          }
          // Dropout, range noise and packing, column by column in beam order.
          for (int i = 0; i < nc; ++i) {
            const int c = c0 + i;
            ColumnNoise noise(sweep_seed, c);
            const std::size_t cs = static_cast<std::size_t>(c);
            std::size_t out = cs * static_cast<std::size_t>(num_beams);
            for (int b = 0; b < num_beams; ++b) {
              const std::size_t k = static_cast<std::size_t>(i * num_beams + b);
              if (hit_geom[k] == RTC_INVALID_GEOMETRY_ID) continue;
              if (dropout > 0.0 && noise.Uniform() < dropout) continue;
              const float range_m = hit_t[k] + (sigma > 0.0f ? sigma * noise.Normal() : 0.0f);
              if (range_m < min_range || range_m > max_range) continue;
              slot_points[out] = model.ReportedPoint(c, b, range_m, dir_lidar[k]);
              slot_intensity[out] = kIntensityScale * Reflectivity(hit_geom[k]) * cos_incidence[k];
              slot_ring[out] = static_cast<std::uint16_t>(b);
              ++out;
            }
            column_hits[cs] = static_cast<int>(out - cs * static_cast<std::size_t>(num_beams));
          }
        }
      });

  // Pack the columns in order (prefix sum, then a parallel copy).
  std::vector<std::size_t> column_start(static_cast<std::size_t>(num_columns) + 1, 0);
  for (int c = 0; c < num_columns; ++c) {
    column_start[static_cast<std::size_t>(c) + 1] =
        column_start[static_cast<std::size_t>(c)] +
        static_cast<std::size_t>(column_hits[static_cast<std::size_t>(c)]);
  }
  fusion::PointCloud cloud;
  cloud.t_start_s = t_start_s;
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
            const std::uint16_t ring = slot_ring[src + k];
            cloud.points_lidar[dst + k] = slot_points[src + k];
            cloud.intensity[dst + k] = slot_intensity[src + k];
            cloud.ring[dst + k] = ring;
            cloud.time_offset_s[dst + k] = static_cast<float>(model.FiringTimeOffset(c, ring));
          }
        }
      });
  return cloud;
}

}  // namespace sim
