// Shared pieces of the plots: a linear x/y axis box with "nice" ticks, legends, and the frame
// every figure of reports/plots.h shares (canvas, body, title, legend).
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "reports/raster.h"
#include "reports/tum_io.h"

namespace reports {

// The ground truth's colour in every figure.
inline constexpr Color kTruthColor{20, 20, 20, 255};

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
// Legend as one row from (left_px, top_px): swatch, label, then `gap_px` before the next entry.
void DrawLegendRow(Canvas& canvas,
                   double left_px,
                   double top_px,
                   const std::vector<LegendEntry>& entries,
                   double gap_px);

// A mode whose largest error (its peak) is more than this many times the smallest mode's is far
// off the others: a figure draws it off its scale (clamped at the edge, or clipped to the map) and
// names it with its peak. One mode far off (mode gnss dead-reckoning a 60 s outage on the IMU:
// 107 m) flattened every other mode's centimetres to the axis; with it off scale the smallest
// mode's peak spans at least a tenth of the scale.
inline constexpr double kOffScaleRatio = 10.0;

// Per mode, whether its peak is more than kOffScaleRatio times the smallest positive peak.
std::vector<bool> FarOffTheOthers(const std::vector<double>& peaks);

// A mode drawn off a figure's scale, for the note naming it.
struct OffScaleNote {
  std::string mode;
  Color color;
  double peak = 0.0;  // its largest value, in the unit of the note
};
// A scale shared by modes: the largest peak of those not far off the others (FarOffTheOthers),
// and a note (ModeColor of the mode and its index) for each that is.
struct SharedScale {
  double max = 0.0;
  std::vector<bool> far;
  std::vector<OffScaleNote> off_scale;
};
SharedScale SharedScaleOf(const std::vector<double>& peaks, const std::vector<std::string>& modes);

// One line per mode from (x_px, top_px), aligned there (right: its top-right corner):
// "<mode> <what>: max <peak> <unit>", on a light box over the lines it covers.
void DrawOffScaleNotes(Canvas& canvas,
                       double x_px,
                       double top_px,
                       const std::vector<OffScaleNote>& notes,
                       const std::string& what,
                       const std::string& unit,
                       TextAlign align = TextAlign::kRight);

// The frame of a figure: its canvas, title and legend. Render* functions fill one in, then
// draw their axes and series as the body of DrawFigure.
struct FigureFrame {
  int width_px = 1600;
  int height_px = 900;
  Color background = palette::kWhite;
  std::string title;
  Eigen::Vector2d title_px{90.0, 18.0};  // top-left of the title
  std::vector<LegendEntry> legend;
  enum class LegendLayout { kColumn, kRow } legend_layout = LegendLayout::kRow;
  Eigen::Vector2d legend_px{0.0, 0.0};  // kColumn: the box's top-right corner; kRow: top-left
  double legend_gap_px = 28.0;          // kRow: space after each label
};

// Draws the title and the legend of `frame` (on top of the body).
void DrawFrameTitleAndLegend(Canvas& canvas, const FigureFrame& frame);

// A figure: a canvas of the frame's size and background, `draw_body(canvas)` (axes, series),
// then the title and the legend on top.
template <class DrawBody>
Canvas DrawFigure(const FigureFrame& frame, DrawBody&& draw_body) {
  Canvas canvas(frame.width_px, frame.height_px, frame.background);
  draw_body(canvas);
  DrawFrameTitleAndLegend(canvas, frame);
  return canvas;
}

// The modes of `items` (rows or points with a `mode`) in the order they first appear.
template <class T>
std::vector<std::string> ModesInOrder(const std::vector<T>& items) {
  std::vector<std::string> modes;
  for (const T& item : items) {
    bool seen = false;
    for (const std::string& mode : modes) seen = seen || mode == item.mode;
    if (!seen) modes.push_back(item.mode);
  }
  return modes;
}

// The modes of a by-mode list (estimates, a report's runs), in its order.
template <class T>
std::vector<std::string> ModeNames(const std::vector<std::pair<std::string, T>>& by_mode) {
  std::vector<std::string> names;
  names.reserve(by_mode.size());
  for (const auto& [mode, value] : by_mode) names.push_back(mode);
  return names;
}

}  // namespace reports
