// Ground classification of one scan for the registration's ground residuals (fusion/ground.h).
#include "fusion/ground.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "common/units.h"

using glio::units::kPi;

namespace fusion {

namespace {

// A plane fit needs points spread over an area: at least 20, a second principal spread (RMS) of
// 0.5 m, so a ring with a few stray points beside it does not pass, and a thickness below a
// quarter of that spread.
constexpr double kMinFitPoints = 20.0;
constexpr double kMinSpreadSq = 0.5 * 0.5;
constexpr double kMaxThicknessRatio = 0.25 * 0.25;
constexpr float kRefitBand = 0.05f;

// Per fine column (`side` x `side`, lowest point per column, infinite if empty): whether ground
// continues into one of its 8 neighbours, i.e. one has its lowest point within `step`.
void MarkSupportedColumns(const std::vector<float>& lowest,
                          int side,
                          float step,
                          std::vector<std::uint8_t>* supported) {
  supported->assign(lowest.size(), 0);
  for (int j = 1; j + 1 < side; ++j) {
    for (int i = 1; i + 1 < side; ++i) {
      const std::size_t c = static_cast<std::size_t>(j * side + i);
      const float z = lowest[c];
      if (!std::isfinite(z)) continue;
      int neighbours = 0;
      for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          if (di == 0 && dj == 0) continue;
          const float zn = lowest[static_cast<std::size_t>((j + dj) * side + i + di)];
          neighbours += std::abs(zn - z) < step;  // false for empty (infinite) columns
        }
      }
      (*supported)[c] = neighbours >= 1;
    }
  }
}

// The scan's plane from its fitted normal: up when the fit failed (zero), zero when steeper
// than the largest tilt.
Eigen::Vector3f ScanPlaneNormal(Eigen::Vector3f fitted, float min_cos_tilt) {
  if (fitted.isZero()) {
    fitted = Eigen::Vector3f::UnitZ();
  } else if (fitted.z() < min_cos_tilt) {
    fitted.setZero();
  }
  return fitted;
}

}  // namespace

GroundClassifier::GroundClassifier(const GroundConfig& config)
    : config_(config),
      min_cos_tilt_(static_cast<float>(std::cos(config.max_tilt_deg * kPi / 180.0))) {}

int GroundClassifier::FineIndex(const Eigen::Vector3f& p) const {
  const float x = p.x() - origin_.x() + half_extent_;
  const float y = p.y() - origin_.y() + half_extent_;
  if (!(x >= 0.0f && y >= 0.0f)) return -1;
  const int i = static_cast<int>(x * inv_fine_);
  const int j = static_cast<int>(y * inv_fine_);
  if (i >= fine_side_ || j >= fine_side_) return -1;
  return j * fine_side_ + i;
}

int GroundClassifier::CoarseIndex(const Eigen::Vector3f& p) const {
  const float x = p.x() - origin_.x() + half_extent_;
  const float y = p.y() - origin_.y() + half_extent_;
  const int i = std::min(coarse_side_ - 1, std::max(0, static_cast<int>(x * inv_coarse_)));
  const int j = std::min(coarse_side_ - 1, std::max(0, static_cast<int>(y * inv_coarse_)));
  return j * coarse_side_ + i;
}

bool GroundClassifier::IsGround(const Eigen::Vector3f& p, int fine) const {
  if (fine < 0) return false;
  const float lowest = lowest_[static_cast<std::size_t>(fine)];
  if (supported_[static_cast<std::size_t>(fine)] == 0 ||
      p.z() - lowest > static_cast<float>(config_.band_m))
    return false;
  const Eigen::Vector3f lowest_point(p.x(), p.y(), lowest);
  return up_.dot(origin_ - lowest_point) >= static_cast<float>(config_.min_depth_m);
}

Eigen::Vector3f GroundClassifier::FitNormal(const PlaneSums& sums) const {
  if (sums.n < kMinFitPoints) return Eigen::Vector3f::Zero();
  const Eigen::Vector3d mean = sums.s / sums.n;
  const Eigen::Matrix3d cov = sums.ss / sums.n - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);
  const Eigen::Vector3d l = eig.eigenvalues();  // ascending
  if (l(1) < kMinSpreadSq || l(0) > kMaxThicknessRatio * l(1)) return Eigen::Vector3f::Zero();
  Eigen::Vector3d n = eig.eigenvectors().col(0);
  if (n.z() < 0.0) n = -n;
  return n.cast<float>();
}

void GroundClassifier::Estimate(const std::vector<Eigen::Vector3f>& points_world,
                                const Eigen::Vector3f& lidar_world,
                                const Eigen::Vector3f& body_up_world,
                                float max_range_m) {
  origin_ = lidar_world;
  up_ = body_up_world;
  const float cell = static_cast<float>(config_.cell_m);
  const int per_coarse = std::max(1, static_cast<int>(std::lround(config_.normal_cell_m / cell)));
  coarse_side_ = std::max(
      1, static_cast<int>(std::ceil(2.0f * max_range_m / (cell * static_cast<float>(per_coarse)))));
  fine_side_ = coarse_side_ * per_coarse;
  half_extent_ = 0.5f * static_cast<float>(fine_side_) * cell;
  inv_fine_ = 1.0f / cell;
  inv_coarse_ = 1.0f / (cell * static_cast<float>(per_coarse));
  lowest_.assign(static_cast<std::size_t>(fine_side_) * static_cast<std::size_t>(fine_side_),
                 std::numeric_limits<float>::infinity());
  const std::size_t num_coarse =
      static_cast<std::size_t>(coarse_side_) * static_cast<std::size_t>(coarse_side_);
  coarse_sums_.assign(num_coarse, PlaneSums{});
  normals_.assign(num_coarse, Eigen::Vector3f::Zero());

  for (const Eigen::Vector3f& p : points_world) {
    const int f = FineIndex(p);
    if (f >= 0) {
      float& lowest = lowest_[static_cast<std::size_t>(f)];
      lowest = std::min(lowest, p.z());
    }
  }
  MarkSupportedColumns(lowest_, fine_side_, static_cast<float>(config_.step_m), &supported_);
  // Plane fits per coarse cell, twice. The first takes the points within kRefitBand of their
  // column's lowest point (the feet of trunks and low clutter in the band would tilt it), the
  // second the ground points within kRefitBand of the first plane.
  // Each point is classified once here; the second fit reads the flags.
  is_ground_.resize(points_world.size());
  for (std::size_t i = 0; i < points_world.size(); ++i) {
    const Eigen::Vector3f& p = points_world[i];
    const int f = FineIndex(p);
    is_ground_[i] = IsGround(p, f) ? 1 : 0;
    if (is_ground_[i] == 0 || p.z() - lowest_[static_cast<std::size_t>(f)] > kRefitBand) continue;
    coarse_sums_[static_cast<std::size_t>(CoarseIndex(p))].Add((p - origin_).cast<double>());
  }
  planes_.assign(num_coarse, Eigen::Vector4f::Zero());
  for (std::size_t c = 0; c < num_coarse; ++c) {
    const Eigen::Vector3f n = FitNormal(coarse_sums_[c]);
    if (n.isZero()) continue;
    const Eigen::Vector3f centroid = (coarse_sums_[c].s / coarse_sums_[c].n).cast<float>();
    planes_[c] = Eigen::Vector4f(n.x(), n.y(), n.z(), -n.dot(centroid));
    coarse_sums_[c] = PlaneSums{};
  }
  PlaneSums all;
  num_ground_ = 0;
  for (std::size_t i = 0; i < points_world.size(); ++i) {
    if (is_ground_[i] == 0) continue;
    ++num_ground_;
    const Eigen::Vector3f& p = points_world[i];
    const std::size_t c = static_cast<std::size_t>(CoarseIndex(p));
    const Eigen::Vector3f d = p - origin_;
    const Eigen::Vector4f& plane = planes_[c];
    if (!plane.isZero()) {
      if (std::abs(plane.head<3>().dot(d) + plane(3)) > kRefitBand) continue;
      coarse_sums_[c].Add(d.cast<double>());
    }
    all.Add(d.cast<double>());
  }
  // The scan's plane; up when its ground points do not fix one; none when it is too steep.
  scan_normal_ = ScanPlaneNormal(FitNormal(all), min_cos_tilt_);
  for (std::size_t c = 0; c < num_coarse; ++c) {
    const Eigen::Vector3f n =
        planes_[c].isZero() ? Eigen::Vector3f::Zero() : FitNormal(coarse_sums_[c]);
    if (n.isZero()) {
      normals_[c] = scan_normal_;  // a line or too few points: the scan's plane
    } else if (n.z() >= min_cos_tilt_) {
      normals_[c] = n;
    } else {
      normals_[c].setZero();  // a steep surface: not ground
    }
  }
}

Eigen::Vector3f GroundClassifier::NormalAt(const Eigen::Vector3f& p_world) const {
  if (lowest_.empty() || !IsGround(p_world, FineIndex(p_world))) return Eigen::Vector3f::Zero();
  return normals_[static_cast<std::size_t>(CoarseIndex(p_world))];
}

}  // namespace fusion
