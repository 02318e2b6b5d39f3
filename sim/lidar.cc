// Spinning LiDAR simulation: manufacturer beam layouts and the sensor model (the packet ray
// casting of a sweep: sim/lidar_sweep.cc).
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

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "common/units.h"

using glio::units::kDegToRad;
using glio::units::kPi;

namespace sim {
namespace {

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

}  // namespace sim
