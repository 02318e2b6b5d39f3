// sweep.png: the first outage's max error and recovery time of every run against the swept
// value, per mode the median over the runs and the 10-90 % band; a mode far off the others in max
// error is clamped at the top of its panel and named (kOffScaleRatio).
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "reports/plots.h"
#include "reports/plots_axes.h"

namespace reports {

namespace {

// The sweep's points by mode (in order of appearance) and swept value, and their ranges.
struct SweepGroups {
  std::vector<std::string> modes;
  std::map<std::string, std::map<double, std::vector<const SweepPoint*>>> by_mode;
  double x0 = std::numeric_limits<double>::infinity();
  double x1 = -std::numeric_limits<double>::infinity();
  double max_err = 0.0;  // of the modes on the max-error panel's scale
  double max_rec = 0.0;
  std::vector<OffScaleNote> off_scale;  // max-error panel: modes far off the others, clamped
};

SweepGroups GroupSweep(const SweepPlot& plot) {
  SweepGroups g;
  g.modes = ModesInOrder(plot.points);
  for (const SweepPoint& p : plot.points) {
    g.by_mode[p.mode][p.x].push_back(&p);
    g.x0 = std::min(g.x0, p.x);
    g.x1 = std::max(g.x1, p.x);
    if (p.recovery_s) g.max_rec = std::max(g.max_rec, *p.recovery_s);
  }
  // A mode far off the others in max error (gnss dead-reckoning the outages on the IMU) is
  // clamped at the top, so the others' errors stay readable (kOffScaleRatio).
  std::vector<double> peaks(g.modes.size(), 0.0);
  for (const SweepPoint& p : plot.points) {
    const std::size_t k = static_cast<std::size_t>(
        std::find(g.modes.begin(), g.modes.end(), p.mode) - g.modes.begin());
    if (std::isfinite(p.max_error_m)) peaks[k] = std::max(peaks[k], p.max_error_m);
  }
  SharedScale scale = SharedScaleOf(peaks, g.modes);
  g.max_err = scale.max;
  g.off_scale = std::move(scale.off_scale);
  if (!(g.x1 > g.x0)) {
    g.x0 -= 1.0;
    g.x1 += 1.0;
  }
  return g;
}

// Quantile `f` of ascending values (linear between neighbours).
double Quantile(const std::vector<double>& v, double f) {
  const double pos = f * static_cast<double>(v.size() - 1);
  const auto a = static_cast<std::size_t>(std::floor(pos));
  const std::size_t b = std::min(a + 1, v.size() - 1);
  return v[a] + (pos - static_cast<double>(a)) * (v[b] - v[a]);
}

// One mode in one sweep panel (max error, or recovery time when `rec`): each run as a dot (a
// cross at the top: never recovered), the median over the runs of each x as a line, and the
// 10-90 % band.
void DrawSweepSeries(Canvas& canvas,
                     const Axes& ax,
                     const std::map<double, std::vector<const SweepPoint*>>& by_x,
                     Color c,
                     bool rec) {
  std::vector<Eigen::Vector2d> median, lo, hi;
  for (const auto& [x, pts] : by_x) {
    std::vector<double> v;
    for (const SweepPoint* p : pts) {
      if (rec && !p->recovery_scored) continue;
      if (rec && !p->recovery_s) {
        const Eigen::Vector2d top = ax.P(x, ax.y_max);
        canvas.DrawLine(top + Eigen::Vector2d(-5, 2), top + Eigen::Vector2d(5, 12), c, 2.5);
        canvas.DrawLine(top + Eigen::Vector2d(-5, 12), top + Eigen::Vector2d(5, 2), c, 2.5);
        continue;
      }
      const double y = rec ? *p->recovery_s : p->max_error_m;
      v.push_back(y);
      canvas.FillCircle(ax.Clamped(x, y), 3.5, c.WithAlpha(0.5));
    }
    if (v.empty()) continue;
    std::sort(v.begin(), v.end());
    median.push_back(ax.Clamped(x, Quantile(v, 0.5)));
    lo.push_back(ax.Clamped(x, Quantile(v, 0.1)));
    hi.push_back(ax.Clamped(x, Quantile(v, 0.9)));
  }
  if (median.size() > 1) {
    std::vector<Eigen::Vector2d> band = hi;
    band.insert(band.end(), lo.rbegin(), lo.rend());
    canvas.FillPolygon(band, c.WithAlpha(0.18));
  }
  canvas.DrawPolyline(median, c, 3.0);
  for (const Eigen::Vector2d& m : median) canvas.FillCircle(m, 5.0, c);
}

}  // namespace

Canvas RenderSweep(const SweepPlot& plot) {
  const SweepGroups groups = GroupSweep(plot);
  FigureFrame frame;
  frame.width_px = plot.width_px;
  frame.height_px = plot.height_px;
  frame.title = plot.title;
  for (std::size_t k = 0; k < groups.modes.size(); ++k) {
    frame.legend.push_back({groups.modes[k] + " median, 10-90 % band",
                            ModeColor(groups.modes[k], static_cast<int>(k)),
                            LegendEntry::Kind::kLine});
  }
  frame.legend_px = {100.0, 62.0};
  frame.legend_gap_px = 30.0;
  // Two panels side by side: max error during the outage, recovery time.
  const double gap = 110.0;
  const double panel_w = (plot.width_px - 100.0 - 40.0 - gap) / 2.0;
  return DrawFigure(frame, [&](Canvas& canvas) {
    for (int panel = 0; panel < 2; ++panel) {
      const bool rec = panel == 1;
      Axes ax;
      ax.left_px = 100.0 + panel * (panel_w + gap);
      ax.right_px = ax.left_px + panel_w;
      ax.top_px = 120.0;
      ax.bottom_px = plot.height_px - 80.0;
      const double pad = 0.03 * (groups.x1 - groups.x0);
      ax.x_min = groups.x0 - pad;
      ax.x_max = groups.x1 + pad;
      ax.y_min = 0.0;
      ax.y_max = rec ? (groups.max_rec > 0 ? 1.15 * groups.max_rec : 1.0)
                     : (groups.max_err > 0 ? 1.1 * groups.max_err : 1.0);
      ax.Draw(
          canvas, plot.x_label,
          rec ? "recovery time [s] (x at top: never recovered)" : "max error during outage [m]");
      for (std::size_t k = 0; k < groups.modes.size(); ++k) {
        DrawSweepSeries(canvas, ax, groups.by_mode.at(groups.modes[k]),
                        ModeColor(groups.modes[k], static_cast<int>(k)), rec);
      }
      if (!rec) {
        DrawOffScaleNotes(canvas, ax.left_px + 10.0, ax.top_px + 8.0, groups.off_scale, "off scale",
                          "m", TextAlign::kLeft);
      }
    }
  });
}

}  // namespace reports
