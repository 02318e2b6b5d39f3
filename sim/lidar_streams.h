// The counter-derived random streams of a LiDAR sweep (internal to SimulateSweep,
// sim/lidar_sweep.cc): each column draws its noise from its own stream, so a sweep is the same
// with any thread count.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>

namespace sim::sweep_streams {

// splitmix64 (Steele, Lea, Flood 2014): a small counter-based generator, cheap to seed per column
// so each column draws its own noise independent of the thread that casts it.
inline std::uint64_t SplitMix64(std::uint64_t* state) {
  std::uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Salt of the per-column stream of the beam-divergence draws (the range noise and dropout use
// the unsalted stream), and of the sweep's foliage seed (free paths in crowns and grass).
inline constexpr std::uint64_t kDivergenceSalt = 0x6A09E667F3BCC908ull;
inline constexpr std::uint64_t kFoliageSalt = 0xBB67AE8584CAA73Bull;
inline constexpr std::uint64_t kMixedSalt = 0x3C6EF372FE94F82Bull;  // second sub-rays' directions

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

// A beam direction spread over the divergence cone: Gaussian footprint whose 1/e^2 full angle is
// the configured divergence (sigma = divergence / 4).
inline Eigen::Vector3f Diverge(const Eigen::Vector3f& d,
                               double divergence_rad,
                               ColumnNoise* noise) {
  const Eigen::Vector3f helper =
      std::abs(d.z()) < 0.9f ? Eigen::Vector3f::UnitZ() : Eigen::Vector3f::UnitX();
  const Eigen::Vector3f u = d.cross(helper).normalized();
  const Eigen::Vector3f w = d.cross(u);
  const float sigma = static_cast<float>(divergence_rad / 4.0);
  const float a = sigma * noise->Normal();
  const float b = sigma * noise->Normal();
  return (d + a * u + b * w).normalized();
}

}  // namespace sim::sweep_streams
