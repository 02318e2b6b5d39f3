// errors.png: translation and rotation error of every mode against time, outages shaded, over
// a strip of the GNSS receiver state.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "reports/plots.h"
#include "reports/plots_axes.h"

namespace reports {

namespace {

// errors.png: two panels (translation, rotation) and a GNSS-state strip under them.
struct ErrorsLayout {
  Axes panels[2];
  std::vector<OffScaleNote> off_scale[2];  // per panel, the modes drawn clamped at its top
  Axes strip;                              // the x axis of the strip; top_px/bottom_px: its band
};

// The y range of one panel and the modes off its scale, from each mode's largest error.
double PanelMax(const ErrorsPlot& plot,
                const std::vector<std::string>& modes,
                bool rot,
                std::vector<OffScaleNote>* off_scale) {
  std::vector<double> peak(modes.size(), 0.0);
  for (const ErrorRow& r : plot.rows) {
    const auto it = std::find(modes.begin(), modes.end(), r.mode);
    const double v = rot ? r.rot_err_deg : r.trans_err_m;
    if (it != modes.end() && std::isfinite(v))
      peak[it - modes.begin()] = std::max(peak[it - modes.begin()], v);
  }
  SharedScale scale = SharedScaleOf(peak, modes);
  *off_scale = std::move(scale.off_scale);
  return scale.max > 0.0 ? 1.1 * scale.max : 1.0;
}

ErrorsLayout LayOutErrors(const ErrorsPlot& plot, const std::vector<std::string>& modes) {
  // The time range of the rows.
  double t0 = std::numeric_limits<double>::infinity();
  double t1 = -t0;
  for (const ErrorRow& r : plot.rows) {
    t0 = std::min(t0, r.t_s);
    t1 = std::max(t1, r.t_s);
  }
  if (!(t1 > t0)) {
    t0 = 0.0;
    t1 = 1.0;
  }
  const double left = 100.0;
  const double right = plot.width_px - 30.0;
  const double strip_h = 26.0;
  const double bottom_all = plot.height_px - 70.0;
  const double strip_top = bottom_all - strip_h;
  const double panel_gap = 70.0;
  const double top0 = 110.0;
  const double panel_h = (strip_top - 55.0 - top0 - panel_gap) / 2.0;
  ErrorsLayout layout;
  for (int panel = 0; panel < 2; ++panel) {
    Axes& ax = layout.panels[panel];
    ax.left_px = left;
    ax.right_px = right;
    ax.top_px = top0 + panel * (panel_h + panel_gap);
    ax.bottom_px = ax.top_px + panel_h;
    ax.x_min = t0;
    ax.x_max = t1;
    ax.y_min = 0.0;
    ax.y_max = PanelMax(plot, modes, panel == 1, &layout.off_scale[panel]);
  }
  layout.strip.left_px = left;
  layout.strip.right_px = right;
  layout.strip.top_px = strip_top;
  layout.strip.bottom_px = strip_top + strip_h;
  layout.strip.x_min = t0;
  layout.strip.x_max = t1;
  return layout;
}

// One panel of errors.png: the outages shaded, the axes, each mode's error against time, and
// a note at the top right naming each mode off the scale with its largest error.
void DrawErrorPanel(Canvas& canvas,
                    const Axes& ax,
                    const ErrorsPlot& plot,
                    const std::vector<std::string>& modes,
                    const std::vector<OffScaleNote>& off_scale,
                    bool rot) {
  for (const TimeInterval& iv : plot.outages) {
    canvas.FillRect(ax.X(std::max(iv.start_s, ax.x_min)), ax.top_px,
                    ax.X(std::min(iv.end_s, ax.x_max)), ax.bottom_px, kOutageColor.WithAlpha(0.25));
  }
  ax.Draw(canvas, "time [s]",
          rot ? "rotation error [deg] (unaligned)" : "translation error [m] (unaligned)");
  for (std::size_t k = 0; k < modes.size(); ++k) {
    std::vector<Eigen::Vector2d> line;
    for (const ErrorRow& r : plot.rows) {
      if (r.mode == modes[k])
        line.push_back(ax.Clamped(r.t_s, rot ? r.rot_err_deg : r.trans_err_m));
    }
    canvas.DrawPolyline(line, ModeColor(modes[k], static_cast<int>(k)), 2.0);
  }
  DrawOffScaleNotes(canvas, ax.right_px - 10.0, ax.top_px + 8.0, off_scale, "off scale",
                    rot ? "deg" : "m");
}

// The GNSS-state strip: the first mode's receiver state against time, with the time axis.
void DrawGnssStrip(Canvas& canvas,
                   const Axes& strip,
                   const ErrorsPlot& plot,
                   const std::vector<std::string>& modes) {
  const double top = strip.top_px;
  const double bottom = strip.bottom_px;
  if (!modes.empty()) {
    const ErrorRow* prev = nullptr;
    for (const ErrorRow& r : plot.rows) {
      if (r.mode != modes.front()) continue;
      if (prev != nullptr) {
        canvas.FillRect(strip.X(prev->t_s), top, strip.X(r.t_s) + 0.5, bottom,
                        GnssStateColor(prev->gnss_state));
      }
      prev = &r;
    }
  }
  canvas.StrokeRect(strip.left_px, top, strip.right_px, bottom, palette::kBlack, 1.0);
  TextStyle strip_label = PlotSmallStyle();
  strip_label.align = TextAlign::kRight;
  canvas.DrawText(strip.left_px - 8, top + 6, "GNSS", strip_label);
  const std::vector<double> ticks = NiceTicks(strip.x_min, strip.x_max, 10);
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
  TextStyle tick = PlotSmallStyle(Color{60, 60, 60, 255});
  tick.align = TextAlign::kCentre;
  for (double v : ticks) {
    canvas.DrawLine({strip.X(v), bottom}, {strip.X(v), bottom + 6}, palette::kBlack, 1.5);
    canvas.DrawText(strip.X(v), bottom + 10, TickLabel(v, step), tick);
  }
  TextStyle xl = PlotSmallStyle();
  xl.align = TextAlign::kCentre;
  canvas.DrawText(0.5 * (strip.left_px + strip.right_px), bottom + 32, "time [s]", xl);
}

// The errors legend: modes, outage shading, GNSS states.
std::vector<LegendEntry> ErrorsLegend(const std::vector<std::string>& modes,
                                      const ErrorsPlot& plot) {
  std::vector<LegendEntry> legend;
  for (std::size_t k = 0; k < modes.size(); ++k) {
    legend.push_back(
        {modes[k], ModeColor(modes[k], static_cast<int>(k)), LegendEntry::Kind::kLine});
  }
  if (!plot.outages.empty())
    legend.push_back({"outage", kOutageColor.WithAlpha(0.5), LegendEntry::Kind::kBox});
  for (const char* s : {"fixed", "float", "single", "none"}) {
    legend.push_back({s, GnssStateColor(s), LegendEntry::Kind::kBox});
  }
  return legend;
}

}  // namespace

Canvas RenderErrors(const ErrorsPlot& plot) {
  const std::vector<std::string> modes = ModesInOrder(plot.rows);
  const ErrorsLayout layout = LayOutErrors(plot, modes);
  FigureFrame frame;
  frame.width_px = plot.width_px;
  frame.height_px = plot.height_px;
  frame.title = plot.title;
  frame.legend = ErrorsLegend(modes, plot);
  frame.legend_px = {layout.panels[0].left_px, 62.0};  // one row under the title
  return DrawFigure(frame, [&](Canvas& canvas) {
    for (int panel = 0; panel < 2; ++panel) {
      DrawErrorPanel(canvas, layout.panels[panel], plot, modes, layout.off_scale[panel],
                     panel == 1);
    }
    DrawGnssStrip(canvas, layout.strip, plot, modes);
  });
}

}  // namespace reports
