// Shared pieces of the plots: a linear x/y axis box with "nice" ticks, and a legend.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "reports/raster.h"
#include "reports/tum_io.h"

namespace reports {

// Text styles of the figures: titles (scale 3) and labels (scale 2).
TextStyle PlotTitleStyle();
TextStyle PlotSmallStyle(Color color = palette::kBlack);

// Index of the pose nearest in time to `stamp` (stamps ascending, t not empty).
std::size_t NearestIndex(const Trajectory& t, double stamp);

// Round tick values covering [lo, hi] with about `target` steps (1-2-5 steps).
std::vector<double> NiceTicks(double lo, double hi, int target);
// Tick label with as many decimals as the step needs.
std::string TickLabel(double value, double step);

// A rectangular plot area mapping data (x right, y up) into pixels.
struct Axes {
  double left_px = 0, top_px = 0, right_px = 0, bottom_px = 0;
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;

  double X(double x) const;
  double Y(double y) const;
  Eigen::Vector2d P(double x, double y) const { return {X(x), Y(y)}; }
  // Frame, grid, ticks, tick labels and axis labels.
  void Draw(Canvas& canvas, const std::string& x_label, const std::string& y_label) const;
  // Keeps drawing inside the box: clamps a data point to the visible range.
  Eigen::Vector2d Clamped(double x, double y) const;
};

struct LegendEntry {
  std::string label;
  Color color;
  enum class Kind { kLine, kDashed, kDot, kBox } kind = Kind::kLine;
};

// Legend box with its top-right corner at (x, y); returns its height in pixels.
double DrawLegend(Canvas& canvas,
                  double right_px,
                  double top_px,
                  const std::vector<LegendEntry>& entries);

}  // namespace reports
