// Axes, ticks and legend of the report plots.
#include "reports/plots_axes.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "reports/plots.h"

namespace reports {

TextStyle PlotTitleStyle() {
  TextStyle s;
  s.scale = 3.0;
  return s;
}

TextStyle PlotSmallStyle(Color color) {
  TextStyle s;
  s.scale = 2.0;
  s.color = color;
  return s;
}

std::size_t NearestIndex(const Trajectory& t, double stamp) {
  const auto it = std::lower_bound(t.t_s.begin(), t.t_s.end(), stamp);
  if (it == t.t_s.end()) return t.size() - 1;
  const auto k = static_cast<std::size_t>(it - t.t_s.begin());
  return (k > 0 && stamp - t.t_s[k - 1] < *it - stamp) ? k - 1 : k;
}

std::vector<double> NiceTicks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo) || target < 1) return {lo};
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (double v = first; v <= hi + 1e-9 * step; v += step)
    ticks.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return ticks;
}

std::string TickLabel(double value, double step) {
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  return fmt::format("{:.{}f}", value, std::clamp(decimals, 0, 6));
}

double Axes::X(double x) const {
  return left_px + (x - x_min) / (x_max - x_min) * (right_px - left_px);
}

double Axes::Y(double y) const {
  return bottom_px - (y - y_min) / (y_max - y_min) * (bottom_px - top_px);
}

Eigen::Vector2d Axes::Clamped(double x, double y) const {
  return P(std::clamp(x, x_min, x_max), std::clamp(y, y_min, y_max));
}

void Axes::Draw(Canvas& canvas, const std::string& x_label, const std::string& y_label) const {
  const Color grid{228, 228, 228, 255};
  TextStyle tick_style;
  tick_style.scale = 2.0;
  tick_style.color = Color{60, 60, 60, 255};

  // Grid and ticks.
  const std::vector<double> xt = NiceTicks(x_min, x_max, 10);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0;
  for (double v : xt) {
    const double px = X(v);
    canvas.DrawLine({px, top_px}, {px, bottom_px}, grid, 1.0);
    canvas.DrawLine({px, bottom_px}, {px, bottom_px + 6}, palette::kBlack, 1.5);
    tick_style.align = TextAlign::kCentre;
    canvas.DrawText(px, bottom_px + 10, TickLabel(v, xstep), tick_style);
  }
  const std::vector<double> yt = NiceTicks(y_min, y_max, 5);
  const double ystep = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (double v : yt) {
    const double py = Y(v);
    canvas.DrawLine({left_px, py}, {right_px, py}, grid, 1.0);
    canvas.DrawLine({left_px - 6, py}, {left_px, py}, palette::kBlack, 1.5);
    tick_style.align = TextAlign::kRight;
    canvas.DrawText(left_px - 10, py - 7, TickLabel(v, ystep), tick_style);
  }
  canvas.StrokeRect(left_px, top_px, right_px, bottom_px, palette::kBlack, 1.5);

  // Axis labels: x centred below the tick labels, y above the axis (no rotated text).
  TextStyle label_style;
  label_style.scale = 2.0;
  label_style.align = TextAlign::kCentre;
  canvas.DrawText(0.5 * (left_px + right_px), bottom_px + 34, x_label, label_style);
  label_style.align = TextAlign::kLeft;
  canvas.DrawText(left_px, top_px - 22, y_label, label_style);
}

double DrawLegend(Canvas& canvas,
                  double right_px,
                  double top_px,
                  const std::vector<LegendEntry>& entries) {
  if (entries.empty()) return 0.0;
  constexpr double kScale = 2.0;
  constexpr double kRow = 24.0;
  constexpr double kSwatch = 30.0;
  double text_w = 0.0;
  for (const LegendEntry& e : entries) text_w = std::max(text_w, TextSize(e.label, kScale).x());
  const double w = 12 + kSwatch + 10 + text_w + 12;
  const double h = 10 + kRow * static_cast<double>(entries.size()) + 4;
  const double x0 = right_px - w;
  canvas.FillRect(x0, top_px, right_px, top_px + h, Color{255, 255, 255, 235});
  canvas.StrokeRect(x0, top_px, right_px, top_px + h, Color{120, 120, 120, 255}, 1.0);
  TextStyle style;
  style.scale = kScale;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const double cy = top_px + 10 + kRow * static_cast<double>(i) + 8;
    const double sx = x0 + 12;
    switch (e.kind) {
      case LegendEntry::Kind::kLine:
        canvas.DrawLine({sx, cy}, {sx + kSwatch, cy}, e.color, 3.0);
        break;
      case LegendEntry::Kind::kDashed:
        canvas.DrawDashedPolyline({{sx, cy}, {sx + kSwatch, cy}}, e.color, 3.0, 7.0, 4.0);
        break;
      case LegendEntry::Kind::kDot:
        canvas.FillCircle({sx + 0.5 * kSwatch, cy}, 5.0, e.color);
        break;
      case LegendEntry::Kind::kBox:
        canvas.FillRect(sx, cy - 7, sx + kSwatch, cy + 7, e.color);
        break;
    }
    canvas.DrawText(sx + kSwatch + 10, cy - 7, e.label, style);
  }
  return h;
}

void DrawLegendRow(Canvas& canvas,
                   double left_px,
                   double top_px,
                   const std::vector<LegendEntry>& entries,
                   double gap_px) {
  constexpr double kSwatch = 28.0;
  double x = left_px;
  const double y = top_px;
  for (const LegendEntry& e : entries) {
    const double w = TextSize(e.label, 2.0).x();
    switch (e.kind) {
      case LegendEntry::Kind::kLine:
        canvas.DrawLine({x, y + 7}, {x + kSwatch, y + 7}, e.color, 3.0);
        break;
      case LegendEntry::Kind::kDashed:
        canvas.DrawDashedPolyline({{x, y + 7}, {x + kSwatch, y + 7}}, e.color, 3.0, 7.0, 4.0);
        break;
      case LegendEntry::Kind::kDot:
        canvas.FillCircle({x + 0.5 * kSwatch, y + 7}, 5.0, e.color);
        break;
      case LegendEntry::Kind::kBox:
        canvas.FillRect(x, y, x + kSwatch, y + 14, e.color);
        break;
    }
    canvas.DrawText(x + 36, y, e.label, PlotSmallStyle());
    x += 36 + w + gap_px;
  }
}

void DrawFrameTitleAndLegend(Canvas& canvas, const FigureFrame& frame) {
  canvas.DrawText(frame.title_px.x(), frame.title_px.y(), frame.title, PlotTitleStyle());
  if (frame.legend_layout == FigureFrame::LegendLayout::kColumn) {
    DrawLegend(canvas, frame.legend_px.x(), frame.legend_px.y(), frame.legend);
  } else {
    DrawLegendRow(canvas, frame.legend_px.x(), frame.legend_px.y(), frame.legend,
                  frame.legend_gap_px);
  }
}

std::vector<bool> FarOffTheOthers(const std::vector<double>& peaks) {
  double smallest = std::numeric_limits<double>::infinity();
  for (const double v : peaks) {
    if (v > 0.0) smallest = std::min(smallest, v);
  }
  std::vector<bool> far(peaks.size(), false);
  for (std::size_t k = 0; k < peaks.size(); ++k) {
    far[k] = std::isfinite(smallest) && peaks[k] > kOffScaleRatio * smallest;
  }
  return far;
}

SharedScale SharedScaleOf(const std::vector<double>& peaks, const std::vector<std::string>& modes) {
  SharedScale s;
  s.far = FarOffTheOthers(peaks);
  for (std::size_t k = 0; k < peaks.size(); ++k) {
    if (s.far[k]) {
      s.off_scale.push_back({modes[k], ModeColor(modes[k], static_cast<int>(k)), peaks[k]});
    } else {
      s.max = std::max(s.max, peaks[k]);
    }
  }
  return s;
}

void DrawOffScaleNotes(Canvas& canvas,
                       double x_px,
                       double top_px,
                       const std::vector<OffScaleNote>& notes,
                       const std::string& what,
                       const std::string& unit,
                       TextAlign align) {
  double y = top_px;
  for (const OffScaleNote& n : notes) {
    TextStyle style = PlotSmallStyle(n.color);
    style.align = align;
    style.background = true;
    canvas.DrawText(x_px, y, fmt::format("{} {}: max {:.3g} {}", n.mode, what, n.peak, unit),
                    style);
    y += 22.0;
  }
}

}  // namespace reports
