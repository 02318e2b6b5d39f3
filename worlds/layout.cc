// Row and lane geometry of the orchard frame.
#include "worlds/layout.h"

#include <algorithm>
#include <cmath>

#include "common/units.h"

using glio::units::kPi;

namespace worlds {

double RowBowM(const WorldConfig& config, double x_m) {
  const double length = config.row_length_m;
  if (x_m <= 0.0 || x_m >= length) return 0.0;
  const double sine = std::sin(kPi * x_m / length);
  return config.row_curvature_m * sine * sine;
}

double RowBowSlope(const WorldConfig& config, double x_m) {
  const double length = config.row_length_m;
  if (x_m < 0.0 || x_m > length) return 0.0;
  return config.row_curvature_m * kPi / length * std::sin(2.0 * kPi * x_m / length);
}

double RowY(const WorldConfig& config, int row, double x_m) {
  return row * config.row_spacing_m + RowBowM(config, x_m);
}

double LaneCentreY(const WorldConfig& config, int lane, double x_m) {
  return (lane + 0.5) * config.row_spacing_m + RowBowM(config, x_m);
}

int LaneAt(const WorldConfig& config, const Eigen::Vector2d& xy_m) {
  if (xy_m.x() < 0.0 || xy_m.x() > config.row_length_m) return -1;
  const double across = (xy_m.y() - RowBowM(config, xy_m.x())) / config.row_spacing_m;
  if (across < 0.0) return -1;
  const int lane = static_cast<int>(std::floor(across));
  return lane < config.rows - 1 ? lane : -1;
}

Eigen::AlignedBox2d TerrainBounds(const WorldConfig& config) {
  const double bow_lo = std::min(0.0, config.row_curvature_m);
  const double bow_hi = std::max(0.0, config.row_curvature_m);
  const double y_margin = config.row_spacing_m + kTerrainMarginM;
  const Eigen::Vector2d lo(-config.headland_m - kTerrainMarginM, bow_lo - y_margin);
  const Eigen::Vector2d hi(config.row_length_m + config.headland_m + kTerrainMarginM,
                           (config.rows - 1) * config.row_spacing_m + bow_hi + y_margin);
  return Eigen::AlignedBox2d(lo, hi);
}

}  // namespace worlds
