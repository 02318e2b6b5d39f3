// trajectory.png, errors.png and sweep.png on the report raster.
#include "reports/plots.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "reports/plots_axes.h"
#include "reports/world_map.h"

namespace reports {

namespace {

constexpr Color kTruthColor{20, 20, 20, 255};
constexpr Color kOutageColor{240, 210, 40, 255};
constexpr Color kSwitchColor{190, 0, 80, 255};

bool InAny(const std::vector<TimeInterval>& intervals, double t) {
  for (const TimeInterval& iv : intervals) {
    if (t >= iv.start_s && t <= iv.end_s) return true;
  }
  return false;
}

std::vector<Eigen::Vector2d> ToPixels(const MapView& view, const Trajectory& t) {
  std::vector<Eigen::Vector2d> px;
  px.reserve(t.size());
  for (const Eigen::Vector3d& p : t.position_m) px.push_back(view.ToPixel(p.head<2>()));
  return px;
}

Eigen::AlignedBox2d PlotBounds(const TrajectoryPlot& plot) {
  Eigen::AlignedBox2d box;
  const auto add = [&](const Trajectory& t) {
    for (const Eigen::Vector3d& p : t.position_m) box.extend(p.head<2>());
  };
  add(plot.truth);
  for (const auto& [mode, est] : plot.estimates) add(est);
  if (plot.world != nullptr) {
    for (const worlds::Tree& tree : plot.world->trees) {
      const Eigen::Vector2d c = tree.base_m.head<2>();
      box.extend(c + Eigen::Vector2d::Constant(tree.canopy_radius_m));
      box.extend(c - Eigen::Vector2d::Constant(tree.canopy_radius_m));
    }
  }
  if (box.isEmpty()) box = Eigen::AlignedBox2d(Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1));
  box.extend(box.min() - Eigen::Vector2d(3, 3));
  box.extend(box.max() + Eigen::Vector2d(3, 3));
  return box;
}

}  // namespace

Color ModeColor(const std::string& mode, int order) {
  // The same hues as scene.png (harness/run_images.cc).
  if (mode == "glio") return Color{31, 120, 181, 255};
  if (mode == "lio") return Color{255, 127, 14, 255};
  if (mode == "lo") return Color{148, 102, 189, 255};
  if (mode == "gnss") return Color{127, 127, 127, 255};
  const Color others[] = {palette::kGreen, palette::kSkyBlue, palette::kVermillion};
  return others[static_cast<std::size_t>(std::abs(order)) % 3];
}

Color GnssStateColor(const std::string& state) {
  if (state == "fixed") return Color{0, 158, 115, 255};
  if (state == "float") return Color{86, 180, 233, 255};
  if (state == "single") return Color{213, 94, 0, 255};
  return Color{150, 150, 150, 255};
}

std::vector<TimeInterval> OutageIntervals(const RunReport& report) {
  std::vector<TimeInterval> out;
  if (report.runs.empty()) return out;
  for (const OutageScore& o : report.runs.front().second.gnss_outages) {
    out.push_back(TimeInterval{o.start_s, o.start_s + o.duration_s});
  }
  return out;
}

Canvas RenderTrajectory(const TrajectoryPlot& plot) {
  // Legend first: it gets its own column right of the map, so it never hides a trajectory.
  int events = 0;
  for (const auto& [mode, list] : plot.row_switches) events += static_cast<int>(list.size());
  std::vector<LegendEntry> legend = {{"ground truth", kTruthColor, LegendEntry::Kind::kLine}};
  int order = 0;
  for (const auto& [mode, est] : plot.estimates) {
    legend.push_back({mode + " estimate", ModeColor(mode, order++), LegendEntry::Kind::kLine});
  }
  if (!plot.gnss.empty()) {
    for (const char* s : {"fixed", "float", "single"}) {
      legend.push_back({fmt::format("GNSS {}", s), GnssStateColor(s), LegendEntry::Kind::kDot});
    }
  }
  if (!plot.outages.empty()) {
    legend.push_back({"GNSS outage", kOutageColor.WithAlpha(0.6), LegendEntry::Kind::kBox});
  }
  if (events > 0) {
    legend.push_back(
        {fmt::format("row switch ({})", events), kSwitchColor, LegendEntry::Kind::kDot});
  }
  double legend_w = 0.0;
  for (const LegendEntry& e : legend) legend_w = std::max(legend_w, TextSize(e.label, 2.0).x());
  legend_w += 64.0;

  const Eigen::AlignedBox2d bounds = PlotBounds(plot);
  MapMargins margins;
  margins.left_px = 30;
  margins.top_px = 70;
  margins.bottom_px = 60;
  margins.right_px = legend_w + 40.0;
  const double legend_h = 14.0 + 24.0 * static_cast<double>(legend.size());
  const int min_height = static_cast<int>(legend_h + margins.top_px + margins.bottom_px);
  const int height =
      MapView::HeightFor(bounds, plot.width_px, margins, std::max(420, min_height), 2000);
  const MapView view(bounds, plot.width_px, height, margins);
  Canvas canvas(plot.width_px, height, Color{250, 250, 247, 255});

  // Orchard underneath, faded so the trajectories stand out.
  if (plot.world != nullptr) {
    OrchardStyle style;
    style.opacity = 0.55;
    style.labels = true;
    DrawOrchard(canvas, view, *plot.world, style);
  }

  // Outage stretches of the truth: a wide translucent band.
  if (!plot.outages.empty() && !plot.truth.empty()) {
    std::vector<Eigen::Vector2d> run;
    const auto flush = [&] {
      if (run.size() > 1) canvas.DrawPolyline(run, kOutageColor.WithAlpha(0.6), 16.0);
      run.clear();
    };
    for (std::size_t i = 0; i < plot.truth.size(); ++i) {
      if (InAny(plot.outages, plot.truth.t_s[i])) {
        run.push_back(view.ToPixel(plot.truth.position_m[i].head<2>()));
      } else {
        flush();
      }
    }
    flush();
  }

  // Truth (wide, so it shows as a dark edge where an estimate lies on it), then the estimates,
  // then the GNSS fixes by state on top.
  canvas.DrawPolyline(ToPixels(view, plot.truth), kTruthColor, 4.0);
  order = 0;
  for (const auto& [mode, est] : plot.estimates) {
    canvas.DrawPolyline(ToPixels(view, est), ModeColor(mode, order++), 2.0);
  }
  for (const GnssPoint& g : plot.gnss) {
    canvas.FillCircle(view.ToPixel(g.position_m.head<2>()), 2.0,
                      GnssStateColor(g.state).WithAlpha(0.85));
  }

  // Row-switch events: a ring with a cross at the estimate's position at the event start.
  for (const auto& [mode, list] : plot.row_switches) {
    const Trajectory* est = nullptr;
    for (const auto& [m, t] : plot.estimates) {
      if (m == mode) est = &t;
    }
    if (est == nullptr || est->empty()) continue;
    for (const RowSwitchEvent& e : list) {
      const Eigen::Vector2d p =
          view.ToPixel(est->position_m[NearestIndex(*est, e.t_start_s)].head<2>());
      canvas.StrokeCircle(p, 9.0, kSwitchColor, 3.0);
      canvas.DrawLine(p + Eigen::Vector2d(-5, -5), p + Eigen::Vector2d(5, 5), kSwitchColor, 2.5);
      canvas.DrawLine(p + Eigen::Vector2d(-5, 5), p + Eigen::Vector2d(5, -5), kSwitchColor, 2.5);
    }
  }

  // Title, scale bar, legend.
  canvas.DrawText(margins.left_px, 22, plot.title, PlotTitleStyle());
  DrawScaleBar(canvas, view, margins.left_px + 10, height - 18.0);
  DrawLegend(canvas, plot.width_px - 15.0, margins.top_px, legend);
  return canvas;
}

Canvas RenderErrors(const ErrorsPlot& plot) {
  Canvas canvas(plot.width_px, plot.height_px, palette::kWhite);
  canvas.DrawText(90, 18, plot.title, PlotTitleStyle());

  // Modes in order of appearance, and the time range.
  std::vector<std::string> modes;
  double t0 = std::numeric_limits<double>::infinity();
  double t1 = -t0;
  for (const ErrorRow& r : plot.rows) {
    if (std::find(modes.begin(), modes.end(), r.mode) == modes.end()) modes.push_back(r.mode);
    t0 = std::min(t0, r.t_s);
    t1 = std::max(t1, r.t_s);
  }
  if (!(t1 > t0)) {
    t0 = 0.0;
    t1 = 1.0;
  }

  // Two panels (translation, rotation) and a GNSS-state strip.
  const double left = 100.0;
  const double right = plot.width_px - 30.0;
  const double strip_h = 26.0;
  const double bottom_all = plot.height_px - 70.0;
  const double strip_top = bottom_all - strip_h;
  const double panel_gap = 70.0;
  const double top0 = 110.0;
  const double panel_h = (strip_top - 55.0 - top0 - panel_gap) / 2.0;

  const auto y_max = [&](bool rot) {
    double m = 0.0;
    for (const ErrorRow& r : plot.rows) m = std::max(m, rot ? r.rot_err_deg : r.trans_err_m);
    return m > 0.0 ? 1.1 * m : 1.0;
  };
  for (int panel = 0; panel < 2; ++panel) {
    const bool rot = panel == 1;
    Axes ax;
    ax.left_px = left;
    ax.right_px = right;
    ax.top_px = top0 + panel * (panel_h + panel_gap);
    ax.bottom_px = ax.top_px + panel_h;
    ax.x_min = t0;
    ax.x_max = t1;
    ax.y_min = 0.0;
    ax.y_max = y_max(rot);
    for (const TimeInterval& iv : plot.outages) {
      canvas.FillRect(ax.X(std::max(iv.start_s, t0)), ax.top_px, ax.X(std::min(iv.end_s, t1)),
                      ax.bottom_px, kOutageColor.WithAlpha(0.25));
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
  }

  // GNSS state strip from the first mode's rows.
  Axes strip;
  strip.left_px = left;
  strip.right_px = right;
  strip.x_min = t0;
  strip.x_max = t1;
  if (!modes.empty()) {
    const ErrorRow* prev = nullptr;
    for (const ErrorRow& r : plot.rows) {
      if (r.mode != modes.front()) continue;
      if (prev != nullptr) {
        canvas.FillRect(strip.X(prev->t_s), strip_top, strip.X(r.t_s) + 0.5, strip_top + strip_h,
                        GnssStateColor(prev->gnss_state));
      }
      prev = &r;
    }
  }
  canvas.StrokeRect(left, strip_top, right, strip_top + strip_h, palette::kBlack, 1.0);
  TextStyle strip_label = PlotSmallStyle();
  strip_label.align = TextAlign::kRight;
  canvas.DrawText(left - 8, strip_top + 6, "GNSS", strip_label);
  const std::vector<double> ticks = NiceTicks(t0, t1, 10);
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
  TextStyle tick = PlotSmallStyle(Color{60, 60, 60, 255});
  tick.align = TextAlign::kCentre;
  for (double v : ticks) {
    canvas.DrawLine({strip.X(v), strip_top + strip_h}, {strip.X(v), strip_top + strip_h + 6},
                    palette::kBlack, 1.5);
    canvas.DrawText(strip.X(v), strip_top + strip_h + 10, TickLabel(v, step), tick);
  }
  TextStyle xl = PlotSmallStyle();
  xl.align = TextAlign::kCentre;
  canvas.DrawText(0.5 * (left + right), strip_top + strip_h + 32, "time [s]", xl);

  // Legend: modes, outage shading, GNSS states, above the first panel on the right.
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
  // Horizontal legend row under the title.
  double x = left;
  const double y = 62.0;
  for (const LegendEntry& e : legend) {
    const double w = TextSize(e.label, 2.0).x();
    if (e.kind == LegendEntry::Kind::kLine) {
      canvas.DrawLine({x, y + 7}, {x + 28, y + 7}, e.color, 3.0);
    } else {
      canvas.FillRect(x, y, x + 28, y + 14, e.color);
    }
    canvas.DrawText(x + 36, y, e.label, PlotSmallStyle());
    x += 36 + w + 28;
  }
  return canvas;
}

Canvas RenderSweep(const SweepPlot& plot) {
  Canvas canvas(plot.width_px, plot.height_px, palette::kWhite);
  canvas.DrawText(90, 18, plot.title, PlotTitleStyle());

  // Group by mode and x.
  std::vector<std::string> modes;
  std::map<std::string, std::map<double, std::vector<const SweepPoint*>>> groups;
  double x0 = std::numeric_limits<double>::infinity();
  double x1 = -x0;
  double max_err = 0.0;
  double max_rec = 0.0;
  for (const SweepPoint& p : plot.points) {
    if (std::find(modes.begin(), modes.end(), p.mode) == modes.end()) modes.push_back(p.mode);
    groups[p.mode][p.x].push_back(&p);
    x0 = std::min(x0, p.x);
    x1 = std::max(x1, p.x);
    max_err = std::max(max_err, p.max_error_m);
    if (p.recovery_s) max_rec = std::max(max_rec, *p.recovery_s);
  }
  if (!(x1 > x0)) {
    x0 -= 1.0;
    x1 += 1.0;
  }

  const double gap = 110.0;
  const double panel_w = (plot.width_px - 100.0 - 40.0 - gap) / 2.0;
  for (int panel = 0; panel < 2; ++panel) {
    const bool rec = panel == 1;
    Axes ax;
    ax.left_px = 100.0 + panel * (panel_w + gap);
    ax.right_px = ax.left_px + panel_w;
    ax.top_px = 120.0;
    ax.bottom_px = plot.height_px - 80.0;
    const double pad = 0.03 * (x1 - x0);
    ax.x_min = x0 - pad;
    ax.x_max = x1 + pad;
    ax.y_min = 0.0;
    ax.y_max = rec ? (max_rec > 0 ? 1.15 * max_rec : 1.0) : (max_err > 0 ? 1.1 * max_err : 1.0);
    ax.Draw(canvas, plot.x_label,
            rec ? "recovery time [s] (x at top: never recovered)" : "max error during outage [m]");
    for (std::size_t k = 0; k < modes.size(); ++k) {
      const Color c = ModeColor(modes[k], static_cast<int>(k));
      std::vector<Eigen::Vector2d> median, lo, hi;
      for (const auto& [x, pts] : groups[modes[k]]) {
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
          canvas.FillCircle(ax.P(x, y), 3.5, c.WithAlpha(0.5));
        }
        if (v.empty()) continue;
        std::sort(v.begin(), v.end());
        const auto q = [&](double f) {
          const double pos = f * static_cast<double>(v.size() - 1);
          const auto a = static_cast<std::size_t>(std::floor(pos));
          const std::size_t b = std::min(a + 1, v.size() - 1);
          return v[a] + (pos - static_cast<double>(a)) * (v[b] - v[a]);
        };
        median.push_back(ax.P(x, q(0.5)));
        lo.push_back(ax.P(x, q(0.1)));
        hi.push_back(ax.P(x, q(0.9)));
      }
      if (median.size() > 1) {
        std::vector<Eigen::Vector2d> band = hi;
        band.insert(band.end(), lo.rbegin(), lo.rend());
        canvas.FillPolygon(band, c.WithAlpha(0.18));
      }
      canvas.DrawPolyline(median, c, 3.0);
      for (const Eigen::Vector2d& m : median) canvas.FillCircle(m, 5.0, c);
    }
  }

  double x = 100.0;
  for (std::size_t k = 0; k < modes.size(); ++k) {
    const Color c = ModeColor(modes[k], static_cast<int>(k));
    canvas.DrawLine({x, 69}, {x + 28, 69}, c, 3.0);
    const std::string label = modes[k] + " median, 10-90 % band";
    canvas.DrawText(x + 36, 62, label, PlotSmallStyle());
    x += 36 + TextSize(label, 2.0).x() + 30;
  }
  return canvas;
}

void WriteTrajectoryPng(const TrajectoryPlot& plot, const std::string& path) {
  RenderTrajectory(plot).WritePng(path);
}

void WriteErrorsPng(const ErrorsPlot& plot, const std::string& path) {
  RenderErrors(plot).WritePng(path);
}

void WriteSweepPng(const SweepPlot& plot, const std::string& path) {
  RenderSweep(plot).WritePng(path);
}

}  // namespace reports
