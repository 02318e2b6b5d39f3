// trajectory.png on the report raster (errors.png: plots_errors.cc, sweep.png: plots_sweep.cc),
// the colours the figures share, and the PNG writers.
#include "reports/plots.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "reports/plots_axes.h"
#include "reports/plots_run.h"
#include "reports/world_map.h"

namespace reports {

namespace {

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

// A polyline clipped to the map's area (an estimate far off the map is drawn up to its edge).
void DrawOnMap(Canvas& canvas,
               const MapView& view,
               const std::vector<Eigen::Vector2d>& px,
               Color color,
               double width_px) {
  for (const auto& run : ClipPolyline(px, view.PixelBounds())) {
    canvas.DrawPolyline(run, color, width_px);
  }
}

// The trajectory legend: truth, estimates, GNSS states, outages, row-switch events.
std::vector<LegendEntry> TrajectoryLegend(const TrajectoryPlot& plot,
                                          const MapExtent& extent,
                                          const std::vector<double>& peak_m) {
  int events = 0;
  for (const auto& [mode, list] : plot.row_switches) events += static_cast<int>(list.size());
  std::vector<LegendEntry> legend = {{"ground truth", kTruthColor, LegendEntry::Kind::kLine}};
  int order = 0;
  for (const auto& [mode, est] : plot.estimates) {
    const std::size_t k = static_cast<std::size_t>(order);
    const std::string label =
        extent.off_map[k] ? fmt::format("{} estimate (off the map: max {:.3g} m)", mode, peak_m[k])
                          : mode + " estimate";
    legend.push_back({label, ModeColor(mode, order++), LegendEntry::Kind::kLine});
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
  return legend;
}

// Outage stretches of the truth: a wide translucent band.
void DrawOutageBand(Canvas& canvas, const MapView& view, const TrajectoryPlot& plot) {
  if (plot.outages.empty() || plot.truth.empty()) return;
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

// Row-switch events: a ring with a cross at the estimate's position at the event start.
void DrawRowSwitches(Canvas& canvas, const MapView& view, const TrajectoryPlot& plot) {
  const Eigen::AlignedBox2d area = view.PixelBounds();
  for (const auto& [mode, list] : plot.row_switches) {
    const Trajectory* est = nullptr;
    for (const auto& [m, t] : plot.estimates) {
      if (m == mode) est = &t;
    }
    if (est == nullptr || est->empty()) continue;
    for (const RowSwitchEvent& e : list) {
      const Eigen::Vector2d p =
          view.ToPixel(est->position_m[NearestIndex(*est, e.t_start_s)].head<2>());
      if (!area.contains(p)) continue;
      canvas.StrokeCircle(p, 9.0, kSwitchColor, 3.0);
      canvas.DrawLine(p + Eigen::Vector2d(-5, -5), p + Eigen::Vector2d(5, 5), kSwitchColor, 2.5);
      canvas.DrawLine(p + Eigen::Vector2d(-5, 5), p + Eigen::Vector2d(5, -5), kSwitchColor, 2.5);
    }
  }
}

// The orchard (faded, so the trajectories stand out), the outage band, the truth (wide, so it
// shows as a dark edge where an estimate lies on it), the estimates, the GNSS fixes by state on
// top, the row-switch events and the scale bar.
void DrawTrajectoryBody(Canvas& canvas,
                        const MapView& view,
                        const MapMargins& margins,
                        const TrajectoryPlot& plot) {
  if (plot.world != nullptr) {
    OrchardStyle style;
    style.opacity = 0.55;
    style.labels = true;
    DrawOrchard(canvas, view, *plot.world, style);
  }
  DrawOutageBand(canvas, view, plot);
  DrawOnMap(canvas, view, ToPixels(view, plot.truth), kTruthColor, 4.0);
  int order = 0;
  for (const auto& [mode, est] : plot.estimates) {
    DrawOnMap(canvas, view, ToPixels(view, est), ModeColor(mode, order++), 2.0);
  }
  const Eigen::AlignedBox2d area = view.PixelBounds();
  for (const GnssPoint& g : plot.gnss) {
    const Eigen::Vector2d p = view.ToPixel(g.position_m.head<2>());
    if (area.contains(p)) canvas.FillCircle(p, 2.0, GnssStateColor(g.state).WithAlpha(0.85));
  }
  DrawRowSwitches(canvas, view, plot);
  DrawScaleBar(canvas, view, margins.left_px + 10, canvas.height() - 18.0);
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

MapExtent MapExtentOf(const worlds::World* world,
                      const Trajectory& truth,
                      const std::vector<std::pair<std::string, Trajectory>>& estimates,
                      const std::vector<double>& peak_m,
                      double pad_m) {
  const auto extend = [](Eigen::AlignedBox2d* box, const Trajectory& t) {
    for (const Eigen::Vector3d& p : t.position_m) {
      if (p.allFinite()) box->extend(p.head<2>());
    }
  };
  const auto area = [pad_m](const Eigen::AlignedBox2d& box) {
    return (box.sizes() + Eigen::Vector2d::Constant(2.0 * pad_m)).prod();
  };
  Eigen::AlignedBox2d base;
  extend(&base, truth);
  if (world != nullptr) {
    for (const worlds::Tree& tree : world->trees) {
      const Eigen::Vector2d c = tree.base_m.head<2>();
      base.extend(c + Eigen::Vector2d::Constant(tree.canopy_radius_m));
      base.extend(c - Eigen::Vector2d::Constant(tree.canopy_radius_m));
    }
  }
  MapExtent out;
  const std::vector<bool> far = FarOffTheOthers(peak_m);
  Eigen::AlignedBox2d box = base;
  for (std::size_t k = 0; k < estimates.size(); ++k) {
    Eigen::AlignedBox2d with = base;
    extend(&with, estimates[k].second);
    const bool off = far[k] && !base.isEmpty() && area(with) > 2.0 * area(base);
    out.off_map.push_back(off);
    if (!off) extend(&box, estimates[k].second);
  }
  if (box.isEmpty()) box = Eigen::AlignedBox2d(Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1));
  box.extend(box.min() - Eigen::Vector2d::Constant(pad_m));
  box.extend(box.max() + Eigen::Vector2d::Constant(pad_m));
  out.bounds_m = box;
  return out;
}

Canvas RenderTrajectory(const TrajectoryPlot& plot) {
  // Legend first: it gets its own column right of the map, so it never hides a trajectory.
  FigureFrame frame;
  std::vector<double> peak_m;
  for (const auto& [mode, est] : plot.estimates) {
    peak_m.push_back(LargestError(ComputeTrackError(plot.truth, est)));
  }
  const MapExtent extent = MapExtentOf(plot.world, plot.truth, plot.estimates, peak_m, 3.0);
  frame.legend = TrajectoryLegend(plot, extent, peak_m);
  frame.legend_layout = FigureFrame::LegendLayout::kColumn;
  double legend_w = 0.0;
  for (const LegendEntry& e : frame.legend) {
    legend_w = std::max(legend_w, TextSize(e.label, 2.0).x());
  }
  legend_w += 64.0;

  const Eigen::AlignedBox2d& bounds = extent.bounds_m;
  MapMargins margins;
  margins.left_px = 30;
  margins.top_px = 70;
  margins.bottom_px = 60;
  margins.right_px = legend_w + 40.0;
  const double legend_h = 14.0 + 24.0 * static_cast<double>(frame.legend.size());
  const int min_height = static_cast<int>(legend_h + margins.top_px + margins.bottom_px);
  frame.width_px = plot.width_px;
  frame.height_px =
      MapView::HeightFor(bounds, plot.width_px, margins, std::max(420, min_height), 2000);
  frame.background = Color{250, 250, 247, 255};
  frame.title = plot.title;
  frame.title_px = {margins.left_px, 22.0};
  frame.legend_px = {plot.width_px - 15.0, margins.top_px};
  const MapView view(bounds, frame.width_px, frame.height_px, margins);
  return DrawFigure(frame,
                    [&](Canvas& canvas) { DrawTrajectoryBody(canvas, view, margins, plot); });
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
