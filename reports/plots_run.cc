// Run figures: error on the map, pose components, along-track/lateral error, RPE boxes.
#include "reports/plots_run.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/units.h"
#include "reports/plots.h"
#include "reports/plots_axes.h"
#include "reports/world_map.h"

using glio::units::kPi;

namespace reports {

namespace {

constexpr Color kHeadlandColor{235, 225, 200, 255};
constexpr Color kTurnColor{205, 225, 240, 255};
constexpr double kTurnRate_radps = 0.15;  // truth yaw rate above which a stretch is a turn

double YawOf(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

// Roll, pitch, yaw (Z-Y-X) in degrees.
Eigen::Vector3d RpyDeg(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return Eigen::Vector3d(roll, pitch, yaw) * 180.0 / kPi;
}

// [min, max] of values, padded; [0, 1] when empty or flat.
std::pair<double, double> Range(const std::vector<double>& v, bool from_zero) {
  double lo = from_zero ? 0.0 : std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  for (const double x : v) {
    if (!std::isfinite(x)) continue;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  if (!(hi > lo))
    return {lo == lo && std::isfinite(lo) ? lo - 1.0 : 0.0, std::isfinite(hi) ? hi + 1.0 : 1.0};
  const double pad = 0.06 * (hi - lo);
  return {from_zero ? lo : lo - pad, hi + pad};
}

// Time range of the truth.
std::pair<double, double> TimeRange(const Trajectory& truth) {
  if (truth.size() < 2) return {0.0, 1.0};
  return {truth.t_s.front(), truth.t_s.back()};
}

// Panel `k` of `n` stacked axes between top and bottom.
Axes Panel(double width, double top, double bottom, int k, int n, double gap) {
  Axes ax;
  ax.left_px = 110.0;
  ax.right_px = width - 30.0;
  const double h = (bottom - top - gap * (n - 1)) / n;
  ax.top_px = top + k * (h + gap);
  ax.bottom_px = ax.top_px + h;
  return ax;
}

void DrawSeries(Canvas& canvas,
                const Axes& ax,
                const std::vector<double>& t,
                const std::vector<double>& v,
                Color color,
                double width) {
  std::vector<Eigen::Vector2d> px;
  px.reserve(t.size());
  for (std::size_t i = 0; i < t.size() && i < v.size(); ++i) px.push_back(ax.Clamped(t[i], v[i]));
  canvas.DrawPolyline(px, color, width);
}

std::vector<LegendEntry> ModeLegend(const RunFigures& f, bool truth) {
  std::vector<LegendEntry> legend;
  if (truth) legend.push_back({"ground truth", kTruthColor, LegendEntry::Kind::kLine});
  int order = 0;
  for (const auto& [mode, est] : f.estimates) legend.push_back({mode, ModeColor(mode, order++)});
  return legend;
}

// The modes drawn off one pose panel's scale: far off the others in their largest difference
// from the truth at the same time (kOffScaleRatio; angles wrapped, in degrees), and reaching
// further beyond the truth's range than the truth spans, so holding them would at least halve
// the truth's share of the axis. `deviation`: each mode's largest difference.
std::vector<bool> PosesOffScale(const RunFigures& f,
                                const std::vector<double>& truth,
                                const std::vector<std::vector<double>>& values,
                                bool angle,
                                std::vector<double>* deviation) {
  deviation->assign(values.size(), 0.0);
  std::vector<bool> off(values.size(), false);
  if (truth.empty()) return off;
  const auto [lo, hi] = std::minmax_element(truth.begin(), truth.end());
  std::vector<double> beyond(values.size(), 0.0);
  for (std::size_t k = 0; k < values.size(); ++k) {
    const Trajectory& est = f.estimates[k].second;
    for (std::size_t i = 0; i < values[k].size() && i < est.size(); ++i) {
      const double v = values[k][i];
      double d = v - truth[NearestIndex(f.truth, est.t_s[i])];
      if (angle) d = std::remainder(d, 360.0);
      if (!std::isfinite(d)) continue;
      (*deviation)[k] = std::max((*deviation)[k], std::abs(d));
      beyond[k] = std::max({beyond[k], v - *hi, *lo - v});
    }
  }
  const std::vector<bool> far = FarOffTheOthers(*deviation);
  for (std::size_t k = 0; k < values.size(); ++k) off[k] = far[k] && beyond[k] > *hi - *lo;
  return off;
}

// One map panel: the orchard, the truth, the estimate coloured by error, clipped to the map's
// area (an estimate far off the map is drawn up to its edge).
void DrawErrorPath(Canvas& canvas,
                   const MapView& view,
                   const RunFigures& f,
                   const Trajectory& est,
                   const TrackError& e,
                   double max_err,
                   double width_px) {
  if (f.world != nullptr) {
    OrchardStyle style;
    style.opacity = 0.45;
    style.labels = false;
    DrawOrchard(canvas, view, *f.world, style);
  }
  const Eigen::AlignedBox2d area = view.PixelBounds();
  std::vector<Eigen::Vector2d> truth;
  for (const Eigen::Vector3d& p : f.truth.position_m) truth.push_back(view.ToPixel(p.head<2>()));
  for (const auto& run : ClipPolyline(truth, area)) {
    canvas.DrawPolyline(run, kTruthColor.WithAlpha(0.5), 1.5);
  }
  for (std::size_t i = 1; i < est.size() && i < e.norm_m.size(); ++i) {
    double t0 = 0.0, t1 = 1.0;
    const Eigen::Vector2d a = view.ToPixel(est.position_m[i - 1].head<2>());
    const Eigen::Vector2d b = view.ToPixel(est.position_m[i].head<2>());
    if (!ClipSegment(a, b, area, &t0, &t1)) continue;
    canvas.DrawLine(a + t0 * (b - a), a + t1 * (b - a), ErrorColor(e.norm_m[i], max_err), width_px);
  }
}

}  // namespace

TrackError ComputeTrackError(const Trajectory& truth, const Trajectory& estimate) {
  TrackError out;
  if (truth.empty()) return out;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    const std::size_t k = NearestIndex(truth, estimate.t_s[i]);
    const Eigen::Vector3d d = estimate.position_m[i] - truth.position_m[k];
    const double yaw = YawOf(truth.rotation[k]);
    const Eigen::Vector2d along(std::cos(yaw), std::sin(yaw));
    out.t_s.push_back(estimate.t_s[i]);
    out.along_m.push_back(d.head<2>().dot(along));
    out.lateral_m.push_back(-d.x() * along.y() + d.y() * along.x());
    out.norm_m.push_back(d.norm());
  }
  return out;
}

double LargestError(const TrackError& e) {
  double peak = 0.0;
  for (const double v : e.norm_m) {
    if (std::isfinite(v)) peak = std::max(peak, v);
  }
  return peak;
}

Color ErrorColor(double value, double max) {
  const Color stops[] = {{49, 54, 149, 255},
                         {69, 160, 190, 255},
                         {120, 198, 121, 255},
                         {253, 210, 60, 255},
                         {215, 48, 39, 255}};
  const double x = max > 0.0 ? std::clamp(value / max, 0.0, 1.0) * 4.0 : 0.0;
  const int i = std::min(3, static_cast<int>(std::floor(x)));
  return stops[i].Mix(stops[i + 1], x - i);
}

Canvas RenderErrorMap(const RunFigures& f) {
  // The map of the truth (MapExtentOf, without the orchard: the panels show the path, not the
  // whole orchard); the colour scale shared by all panels,
  // up to the largest error of the modes not far off the others (kOffScaleRatio), whose paths
  // show their errors in full red.
  std::vector<TrackError> errors;
  std::vector<double> peak_m;
  for (const auto& [mode, est] : f.estimates) {
    errors.push_back(ComputeTrackError(f.truth, est));
    peak_m.push_back(LargestError(errors.back()));
  }
  const MapExtent extent = MapExtentOf(nullptr, f.truth, f.estimates, peak_m, 2.0);
  const Eigen::AlignedBox2d& box = extent.bounds_m;
  const SharedScale scale = SharedScaleOf(peak_m, ModeNames(f.estimates));
  const double max_err = scale.max;
  MapMargins m;
  m.left_px = 30;
  m.top_px = 50;
  m.bottom_px = 20;
  m.right_px = f.width_px * 0.34;  // the inset's column
  const int panel_h = MapView::HeightFor(box, f.width_px, m, 260, 700);
  const int n = std::max<int>(1, static_cast<int>(f.estimates.size()));
  Canvas canvas(f.width_px, 90 + n * panel_h + 70, Color{250, 250, 247, 255});
  canvas.DrawText(30, 18, f.title + ": translation error along the path", PlotTitleStyle());

  for (int k = 0; k < static_cast<int>(f.estimates.size()); ++k) {
    const auto& [mode, est] = f.estimates[static_cast<std::size_t>(k)];
    const TrackError& e = errors[static_cast<std::size_t>(k)];
    const double y0 = 70.0 + k * panel_h;
    const MapView view(box, f.width_px, panel_h, m);
    Canvas panel(f.width_px, panel_h, Color{250, 250, 247, 255});
    DrawErrorPath(panel, view, f, est, e, max_err, 4.0);
    if (e.norm_m.empty()) continue;
    // Inset: 5 m around the worst pose, drawn at the right.
    const std::size_t worst = static_cast<std::size_t>(
        std::max_element(e.norm_m.begin(), e.norm_m.end()) - e.norm_m.begin());
    const Eigen::Vector2d c = est.position_m[worst].head<2>();
    const Eigen::AlignedBox2d zoom(c - Eigen::Vector2d(2.5, 2.5), c + Eigen::Vector2d(2.5, 2.5));
    const int inset_w = static_cast<int>(m.right_px) - 20;
    MapMargins im{8, 30, 8, 8};
    const MapView inset_view(zoom, inset_w, panel_h - 10, im);
    Canvas inset(inset_w, panel_h - 10, palette::kWhite);
    DrawErrorPath(inset, inset_view, f, est, e, max_err, 5.0);
    inset.FillCircle(inset_view.ToPixel(c), 6.0, palette::kBlack.WithAlpha(0.0));
    inset.StrokeCircle(inset_view.ToPixel(c), 9.0, palette::kBlack, 2.0);
    inset.DrawText(10, 6, fmt::format("worst: {:.3f} m at {:.1f} s", e.norm_m[worst], e.t_s[worst]),
                   PlotSmallStyle());
    inset.StrokeRect(0, 0, inset_w - 1, panel_h - 11, palette::kGrey, 2.0);
    // The inset's visible region, outlined on the map.
    const Eigen::Vector2d a = view.ToPixel(inset_view.ToWorld(Eigen::Vector2d(0, 0)));
    const Eigen::Vector2d b =
        view.ToPixel(inset_view.ToWorld(Eigen::Vector2d(inset_w, panel_h - 10)));
    panel.StrokeRect(std::min(a.x(), b.x()), std::min(a.y(), b.y()), std::max(a.x(), b.x()),
                     std::max(a.y(), b.y()), palette::kBlack, 2.0);
    panel.Blit(inset, f.width_px - inset_w - 10, 5);
    panel.DrawText(36, 6,
                   extent.off_map[static_cast<std::size_t>(k)]
                       ? fmt::format("{} (off the map: max {:.3g} m)", mode, e.norm_m[worst])
                       : mode,
                   PlotSmallStyle(ModeColor(mode, k)));
    canvas.Blit(panel, 0, static_cast<int>(y0));
  }

  // Colour bar.
  const double bar_y = canvas.height() - 45.0;
  for (int i = 0; i < 400; ++i) {
    canvas.FillRect(60 + i, bar_y, 61 + i, bar_y + 16, ErrorColor(i / 399.0 * max_err, max_err));
  }
  canvas.DrawText(60, bar_y + 20, "0 m", PlotSmallStyle());
  const Eigen::Vector4d label = canvas.DrawText(
      470, bar_y, fmt::format("{:.3f} m translation error (unaligned)", max_err), PlotSmallStyle());
  // The modes beyond the scale, after its label: their errors above it are drawn red.
  std::string beyond;
  for (const OffScaleNote& note : scale.off_scale) {
    beyond += fmt::format("{}{} off scale: max {:.3g} m", beyond.empty() ? "" : "; ", note.mode,
                          note.peak);
  }
  if (!beyond.empty()) canvas.DrawText(label.z() + 30.0, bar_y, beyond, PlotSmallStyle());
  return canvas;
}

Canvas RenderPoses(const RunFigures& f) {
  Canvas canvas(f.width_px, 1500, palette::kWhite);
  canvas.DrawText(110, 18, f.title + ": position and attitude against time", PlotTitleStyle());
  const auto [t0, t1] = TimeRange(f.truth);
  const char* labels[6] = {"x [m]", "y [m]", "z [m]", "roll [deg]", "pitch [deg]", "yaw [deg]"};
  // Angles unwrapped, so a U-turn through 180 deg stays one curve.
  const auto component = [](const Trajectory& t, int c) {
    std::vector<double> v;
    for (std::size_t i = 0; i < t.size(); ++i) {
      double x = c < 3 ? t.position_m[i][c] : RpyDeg(t.rotation[i])[c - 3];
      if (c >= 3 && !v.empty()) x = v.back() + std::remainder(x - v.back(), 360.0);
      v.push_back(x);
    }
    return v;
  };
  for (int c = 0; c < 6; ++c) {
    Axes ax = Panel(f.width_px, 100.0, 1440.0, c, 6, 50.0);
    const std::vector<double> truth = component(f.truth, c);
    std::vector<std::vector<double>> values;
    for (const auto& [mode, est] : f.estimates) values.push_back(component(est, c));
    std::vector<double> deviation;
    const std::vector<bool> off = PosesOffScale(f, truth, values, c >= 3, &deviation);
    std::vector<double> all = truth;
    std::vector<OffScaleNote> notes;
    for (std::size_t k = 0; k < values.size(); ++k) {
      const std::string& mode = f.estimates[k].first;
      if (!off[k]) {
        all.insert(all.end(), values[k].begin(), values[k].end());
        continue;
      }
      notes.push_back({mode, ModeColor(mode, static_cast<int>(k)), deviation[k]});
    }
    std::tie(ax.y_min, ax.y_max) = Range(all, false);
    ax.x_min = t0;
    ax.x_max = t1;
    ax.Draw(canvas, c == 5 ? "time [s]" : "", labels[c]);
    DrawSeries(canvas, ax, f.truth.t_s, truth, kTruthColor, 3.0);
    for (std::size_t k = 0; k < values.size(); ++k) {
      const std::string& mode = f.estimates[k].first;
      DrawSeries(canvas, ax, f.estimates[k].second.t_s, values[k],
                 ModeColor(mode, static_cast<int>(k)), 1.8);
    }
    DrawOffScaleNotes(canvas, ax.left_px + 10.0, ax.top_px + 8.0, notes,
                      "off scale (from the truth)", c >= 3 ? "deg" : "m", TextAlign::kLeft);
  }
  DrawLegend(canvas, f.width_px - 30.0, 40.0, ModeLegend(f, true));
  return canvas;
}

Canvas RenderTrack(const RunFigures& f) {
  Canvas canvas(f.width_px, 900, palette::kWhite);
  canvas.DrawText(110, 18, f.title + ": along-track and lateral error", PlotTitleStyle());
  const auto [t0, t1] = TimeRange(f.truth);
  // Both panels share one range, of the modes not far off the others in their largest along-track
  // or lateral error (kOffScaleRatio); those are clamped at the edge and named.
  std::vector<TrackError> errors;
  std::vector<double> peaks;
  for (const auto& [mode, est] : f.estimates) {
    errors.push_back(ComputeTrackError(f.truth, est));
    double peak = 0.0;
    for (const auto* v : {&errors.back().along_m, &errors.back().lateral_m}) {
      for (const double x : *v) {
        if (std::isfinite(x)) peak = std::max(peak, std::abs(x));
      }
    }
    peaks.push_back(peak);
  }
  const SharedScale scale = SharedScaleOf(peaks, ModeNames(f.estimates));
  std::vector<double> all;
  for (std::size_t k = 0; k < errors.size(); ++k) {
    if (scale.far[k]) continue;
    all.insert(all.end(), errors[k].along_m.begin(), errors[k].along_m.end());
    all.insert(all.end(), errors[k].lateral_m.begin(), errors[k].lateral_m.end());
  }
  const auto [lo, hi] = Range(all, false);
  for (int panel = 0; panel < 2; ++panel) {
    Axes ax = Panel(f.width_px, 110.0, 830.0, panel, 2, 70.0);
    ax.x_min = t0;
    ax.x_max = t1;
    ax.y_min = lo;
    ax.y_max = hi;
    // Headlands (the truth in no lane, from errors.csv) and turns (truth yaw rate) underneath.
    for (const ErrorRow& r : f.errors) {
      if (r.mode != (f.estimates.empty() ? "" : f.estimates.front().first)) continue;
      if (r.true_lane < 0) {
        canvas.FillRect(ax.X(r.t_s - 0.05), ax.top_px, ax.X(r.t_s + 0.05), ax.bottom_px,
                        kHeadlandColor);
      }
    }
    for (std::size_t i = 1; i < f.truth.size(); ++i) {
      const double dt = f.truth.t_s[i] - f.truth.t_s[i - 1];
      const double dyaw =
          std::remainder(YawOf(f.truth.rotation[i]) - YawOf(f.truth.rotation[i - 1]), 2.0 * kPi);
      if (dt > 0.0 && std::abs(dyaw / dt) > kTurnRate_radps) {
        canvas.FillRect(ax.X(f.truth.t_s[i - 1]), ax.top_px, ax.X(f.truth.t_s[i]) + 1.0,
                        ax.top_px + 12.0, kTurnColor.Mix(palette::kBlue, 0.4));
      }
    }
    ax.Draw(canvas, panel == 1 ? "time [s]" : "",
            panel == 0 ? "along-track error [m]" : "lateral error [m] (+ left)");
    int order = 0;
    for (std::size_t k = 0; k < errors.size(); ++k) {
      const TrackError& e = errors[k];
      DrawSeries(canvas, ax, e.t_s, panel == 0 ? e.along_m : e.lateral_m,
                 ModeColor(f.estimates[k].first, order++), 1.8);
    }
    DrawOffScaleNotes(canvas, ax.left_px + 10.0, ax.top_px + 20.0, scale.off_scale, "off scale",
                      "m", TextAlign::kLeft);
  }
  std::vector<LegendEntry> legend = ModeLegend(f, false);
  legend.push_back({"headland", kHeadlandColor, LegendEntry::Kind::kBox});
  legend.push_back({"turn (truth)", kTurnColor.Mix(palette::kBlue, 0.4), LegendEntry::Kind::kBox});
  DrawLegend(canvas, f.width_px - 30.0, 40.0, legend);
  return canvas;
}

Canvas RenderRpeBoxes(const RunFigures& f) {
  Canvas canvas(f.width_px, 700, palette::kWhite);
  canvas.DrawText(110, 18, f.title + ": relative translation error by path length",
                  PlotTitleStyle());
  // The scale holds the modes not far off the others in their largest RPE (kOffScaleRatio);
  // those are clamped at the top and named.
  std::vector<double> lengths;
  std::vector<double> peaks;
  for (const auto& [mode, r] : f.report->runs) {
    peaks.push_back(0.0);
    for (const RpeSegment& s : r.rpe_segments) {
      if (std::find(lengths.begin(), lengths.end(), s.length_m) == lengths.end())
        lengths.push_back(s.length_m);
      if (std::isfinite(s.max)) peaks.back() = std::max(peaks.back(), s.max);
    }
  }
  const SharedScale scale = SharedScaleOf(peaks, ModeNames(f.report->runs));
  const double top = scale.max;
  std::sort(lengths.begin(), lengths.end());
  Axes ax = Panel(f.width_px, 110.0, 620.0, 0, 1, 0.0);
  ax.x_min = 0.0;
  ax.x_max = static_cast<double>(lengths.size());
  ax.y_min = 0.0;
  ax.y_max = top > 0.0 ? 1.1 * top : 1.0;
  ax.Draw(canvas, "path length", "RPE translation [m]");
  // The groups are categories: their labels replace the numeric x ticks.
  canvas.FillRect(ax.left_px - 30.0, ax.bottom_px + 2.0, ax.right_px + 30.0, ax.bottom_px + 28.0,
                  palette::kWhite);
  const int modes = static_cast<int>(f.report->runs.size());
  for (std::size_t g = 0; g < lengths.size(); ++g) {
    canvas.DrawText(ax.X(static_cast<double>(g) + 0.5), ax.bottom_px + 6,
                    fmt::format("{:g} m", lengths[g]), [] {
                      TextStyle s = PlotSmallStyle();
                      s.align = TextAlign::kCentre;
                      return s;
                    }());
    int k = 0;
    for (const auto& [mode, r] : f.report->runs) {
      const Color c = ModeColor(mode, k);
      const double w = 0.8 / std::max(1, modes);
      const double x0 = static_cast<double>(g) + 0.1 + k * w, x1 = x0 + 0.8 * w,
                   xm = 0.5 * (x0 + x1);
      ++k;
      for (const RpeSegment& s : r.rpe_segments) {
        if (s.length_m != lengths[g]) continue;
        const auto y = [&](double v) { return ax.Clamped(xm, v).y(); };
        canvas.DrawLine({ax.X(xm), y(s.min)}, {ax.X(xm), y(s.max)}, c, 2.0);
        canvas.FillRect(ax.X(x0), y(s.q3), ax.X(x1), y(s.q1), c.WithAlpha(0.35));
        canvas.StrokeRect(ax.X(x0), y(s.q3), ax.X(x1), y(s.q1), c, 2.0);
        canvas.DrawLine({ax.X(x0), y(s.median)}, {ax.X(x1), y(s.median)}, c, 3.5);
      }
    }
  }
  DrawOffScaleNotes(canvas, ax.left_px + 10.0, ax.top_px + 8.0, scale.off_scale, "off scale", "m",
                    TextAlign::kLeft);
  std::vector<LegendEntry> legend;
  int k = 0;
  for (const auto& [mode, r] : f.report->runs) legend.push_back({mode, ModeColor(mode, k++)});
  DrawLegend(canvas, f.width_px - 30.0, 40.0, legend);
  return canvas;
}

void WriteRunFigures(const RunFigures& f, const std::string& dir) {
  RenderErrorMap(f).WritePng(dir + "/error_map.png");
  RenderPoses(f).WritePng(dir + "/poses.png");
  RenderTrack(f).WritePng(dir + "/track.png");
  bool rpe = false;
  if (f.report != nullptr) {
    for (const auto& [mode, r] : f.report->runs) rpe = rpe || !r.rpe_segments.empty();
  }
  if (rpe) RenderRpeBoxes(f).WritePng(dir + "/rpe.png");
}

}  // namespace reports
