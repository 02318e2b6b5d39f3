// map.png: the orchard seen from above, with the route, legend, scale bar and axes hint.
#include "reports/world_map.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "common/units.h"

using glio::units::kPi;

namespace reports {

namespace {

constexpr Color kCanopyFill{60, 150, 70, 150};
constexpr Color kCanopyEdge{25, 95, 40, 220};
constexpr Color kTrunk{95, 60, 30, 255};
constexpr Color kLane{70, 80, 120, 170};
constexpr Color kRoute = palette::kVermillion;
constexpr Color kInk{30, 30, 30, 255};

Color Faded(Color c, double opacity) { return c.WithAlpha(opacity); }

// Elevation tint, hill shading (exaggerated so that centimetre bumps show) and contour hints.
void DrawTerrain(Canvas& canvas, const MapView& view, const worlds::World& world, double opacity) {
  const worlds::Heightfield& h = world.terrain;
  const worlds::TerrainConfig& tc = world.config.terrain;
  const double z_lo = h.MinHeight(), z_hi = h.MaxHeight();
  const double range = std::max(z_hi - z_lo, 1e-6);
  const double bump_slope = std::max(tc.amplitude_m * 2.0 * kPi / tc.wavelength_m, 1e-6);
  const double exaggeration = 0.35 / bump_slope;
  const double contour = range / 8.0;
  const Color low{196, 220, 168, 255}, high{226, 214, 168, 255};
  const Eigen::Vector3d light = Eigen::Vector3d(-1.0, 1.0, 1.5).normalized();
  const Eigen::Vector2d p0 = view.ToPixel(world.bounds.corner(Eigen::AlignedBox2d::TopLeft));
  const Eigen::Vector2d p1 = view.ToPixel(world.bounds.corner(Eigen::AlignedBox2d::BottomRight));
  const int x0 = std::max(0, static_cast<int>(std::floor(p0.x())));
  const int x1 = std::min(canvas.width() - 1, static_cast<int>(std::ceil(p1.x())));
  const int y0 = std::max(0, static_cast<int>(std::floor(p0.y())));
  const int y1 = std::min(canvas.height() - 1, static_cast<int>(std::ceil(p1.y())));
  const double e = 0.5 / view.scale_px_per_m();  // half a pixel in metres
  for (int py = y0; py <= y1; ++py) {
    for (int px = x0; px <= x1; ++px) {
      const Eigen::Vector2d w = view.ToWorld(Eigen::Vector2d(px + 0.5, py + 0.5));
      if (!world.bounds.contains(w)) continue;
      const double z = h.HeightAt(w.x(), w.y());
      const double dzdx =
          (h.HeightAt(w.x() + 2 * e, w.y()) - h.HeightAt(w.x() - 2 * e, w.y())) / (4 * e);
      const double dzdy =
          (h.HeightAt(w.x(), w.y() + 2 * e) - h.HeightAt(w.x(), w.y() - 2 * e)) / (4 * e);
      const double slope_x = (dzdx - tc.slope_pct / 100.0) * exaggeration;
      const Eigen::Vector3d n = Eigen::Vector3d(-slope_x, -dzdy * exaggeration, 1.0).normalized();
      const double shade = 0.82 + 0.3 * (n.dot(light) - light.z());
      Color c = low.Mix(high, (z - z_lo) / range);
      c.r = static_cast<std::uint8_t>(std::clamp(c.r * shade, 0.0, 255.0));
      c.g = static_cast<std::uint8_t>(std::clamp(c.g * shade, 0.0, 255.0));
      c.b = static_cast<std::uint8_t>(std::clamp(c.b * shade, 0.0, 255.0));
      canvas.BlendPixel(px, py, c, opacity);
      // Contour hint: a pixel where the contour level changes within it.
      if (tc.amplitude_m > 0.0 || tc.slope_pct != 0.0) {
        const double za = h.HeightAt(w.x() - e, w.y() - e), zb = h.HeightAt(w.x() + e, w.y() + e);
        if (std::floor((za - z_lo) / contour) != std::floor((zb - z_lo) / contour)) {
          canvas.BlendPixel(px, py, Color{90, 100, 60, 255}, 0.25 * opacity);
        }
      }
    }
  }
}

// A "nice" length (1, 2 or 5 times a power of ten) close to `target`.
double NiceLength(double target) {
  const double p = std::pow(10.0, std::floor(std::log10(std::max(target, 1e-9))));
  for (double m : {5.0, 2.0, 1.0}) {
    if (m * p <= target) return m * p;
  }
  return p;
}

std::string Number(double v) {
  return std::abs(v - std::round(v)) < 1e-9 ? fmt::format("{:.0f}", v) : fmt::format("{:.1f}", v);
}

}  // namespace

MapView::MapView(const Eigen::AlignedBox2d& bounds_m,
                 int width_px,
                 int height_px,
                 MapMargins margins)
    : bounds_(bounds_m), width_(width_px), height_(height_px), margins_(margins) {
  const double avail_w = std::max(1.0, width_px - margins.left_px - margins.right_px);
  const double avail_h = std::max(1.0, height_px - margins.top_px - margins.bottom_px);
  const Eigen::Vector2d size = bounds_m.sizes().cwiseMax(Eigen::Vector2d(1e-6, 1e-6));
  scale_ = std::min(avail_w / size.x(), avail_h / size.y());
  offset_px_ = Eigen::Vector2d(margins.left_px + 0.5 * (avail_w - scale_ * size.x()),
                               margins.top_px + 0.5 * (avail_h - scale_ * size.y()));
}

int MapView::HeightFor(const Eigen::AlignedBox2d& bounds_m,
                       int width_px,
                       MapMargins margins,
                       int min_height_px,
                       int max_height_px) {
  const Eigen::Vector2d size = bounds_m.sizes().cwiseMax(Eigen::Vector2d(1e-6, 1e-6));
  const double scale = (width_px - margins.left_px - margins.right_px) / size.x();
  const double h = scale * size.y() + margins.top_px + margins.bottom_px;
  return std::clamp(static_cast<int>(std::ceil(h)), min_height_px, max_height_px);
}

Eigen::Vector2d MapView::ToPixel(const Eigen::Vector2d& xy_m) const {
  return Eigen::Vector2d(offset_px_.x() + (xy_m.x() - bounds_.min().x()) * scale_,
                         offset_px_.y() + (bounds_.max().y() - xy_m.y()) * scale_);
}

Eigen::AlignedBox2d MapView::PixelBounds() const {
  Eigen::AlignedBox2d area;
  area.extend(ToPixel(bounds_.min()));
  area.extend(ToPixel(bounds_.max()));
  return area;
}

Eigen::Vector2d MapView::ToWorld(const Eigen::Vector2d& pixel) const {
  return Eigen::Vector2d(bounds_.min().x() + (pixel.x() - offset_px_.x()) / scale_,
                         bounds_.max().y() - (pixel.y() - offset_px_.y()) / scale_);
}

void DrawOrchard(Canvas& canvas,
                 const MapView& view,
                 const worlds::World& world,
                 const OrchardStyle& style) {
  const double k = view.scale_px_per_m();
  const double o = style.opacity;
  if (style.terrain) DrawTerrain(canvas, view, world, o);

  if (style.lanes) {
    for (const worlds::Lane& lane : world.lanes) {
      std::vector<Eigen::Vector2d> px;
      for (const Eigen::Vector2d& p : lane.centre_line) px.push_back(view.ToPixel(p));
      canvas.DrawDashedPolyline(px, Faded(kLane, o), 1.2, 7.0, 5.0);
    }
  }
  for (const worlds::Tree& tree : world.trees) {
    const Eigen::Vector2d c = view.ToPixel(tree.canopy_xy_m);
    canvas.FillCircle(c, tree.canopy_radius_m * k, Faded(kCanopyFill, o));
  }
  for (const worlds::Tree& tree : world.trees) {
    const Eigen::Vector2d c = view.ToPixel(tree.canopy_xy_m);
    canvas.StrokeCircle(c, tree.canopy_radius_m * k, Faded(kCanopyEdge, o), k > 8.0 ? 1.0 : 0.6);
    canvas.FillCircle(view.ToPixel(tree.base_m.head<2>()), std::max(1.2, tree.trunk_radius_m * k),
                      Faded(kTrunk, o));
  }

  if (style.labels) {
    TextStyle label;
    label.scale = 1.5;
    label.color = Faded(kInk, o);
    label.align = TextAlign::kRight;
    for (const worlds::TreeRow& row : world.rows) {
      const Eigen::Vector2d p = view.ToPixel(row.centre_line.front());
      const double x = view.ToPixel(world.bounds.min()).x() - 6.0;
      canvas.DrawText(x, p.y() - 0.5 * TextSize("row", 1.5).y(), fmt::format("row {}", row.index),
                      label);
    }
  }
}

void DrawRoute(Canvas& canvas,
               const MapView& view,
               const worlds::Route& route,
               Color color,
               double width_px,
               double arrow_every_m) {
  if (route.points.empty()) return;
  std::vector<Eigen::Vector2d> px;
  px.reserve(route.points.size());
  for (const worlds::RoutePoint& p : route.points) px.push_back(view.ToPixel(p.xy_m));
  canvas.DrawPolyline(px, color, width_px);

  // Direction arrows: heads along the route every arrow_every_m.
  const double head = std::max(13.0, 5.0 * width_px);
  double next = arrow_every_m * 0.5;
  for (std::size_t i = 1; i < route.points.size(); ++i) {
    if (route.points[i].s_m < next) continue;
    next += arrow_every_m;
    const double h = route.points[i].heading_rad;
    const Eigen::Vector2d dir(std::cos(h), -std::sin(h));  // image y is down
    canvas.DrawArrow(px[i] - dir * head, px[i] + dir * 0.4 * head, color, 0.0, head);
  }

  // Start (circle) and end (square) markers.
  canvas.FillCircle(px.front(), 7.0, palette::kWhite);
  canvas.FillCircle(px.front(), 5.0, palette::kGreen);
  canvas.FillRect(px.back().x() - 5, px.back().y() - 5, px.back().x() + 5, px.back().y() + 5,
                  palette::kWhite);
  canvas.FillRect(px.back().x() - 3.5, px.back().y() - 3.5, px.back().x() + 3.5,
                  px.back().y() + 3.5, kInk);
  TextStyle label;
  label.scale = 1.5;
  label.background = true;
  label.padding_px = 2.0;
  label.background_color = Color{255, 255, 255, 200};
  label.align = TextAlign::kRight;
  canvas.DrawText(px.front().x() - 10, px.front().y() - 6, "start", label);
}

void DrawScaleBar(Canvas& canvas, const MapView& view, double x_px, double y_px) {
  const double k = view.scale_px_per_m();
  const double length_m = NiceLength(view.bounds_m().sizes().x() / 6.0);
  const double w = length_m * k;
  const int segments = 4;
  for (int i = 0; i < segments; ++i) {
    canvas.FillRect(x_px + i * w / segments, y_px - 8, x_px + (i + 1) * w / segments, y_px,
                    i % 2 == 0 ? kInk : palette::kWhite);
  }
  canvas.StrokeRect(x_px, y_px - 8, x_px + w, y_px, kInk, 1.0);
  TextStyle text;
  text.scale = 1.5;
  text.align = TextAlign::kCentre;
  canvas.DrawText(x_px, y_px - 24, "0", text);
  canvas.DrawText(x_px + w, y_px - 24, Number(length_m) + " m", text);
}

void DrawAxesHint(Canvas& canvas, double x_px, double y_px) {
  canvas.DrawArrow({x_px, y_px}, {x_px + 40, y_px}, kInk, 2.0, 9.0);
  canvas.DrawArrow({x_px, y_px}, {x_px, y_px - 40}, kInk, 2.0, 9.0);
  TextStyle text;
  text.scale = 1.5;
  canvas.DrawText(x_px + 46, y_px - 6, "x (along rows)", text);
  canvas.DrawText(x_px + 6, y_px - 46, "y", text);
}

void DrawWorldMap(const worlds::World& world, const std::string& png_path) {
  // Fail before drawing if the file cannot be created.
  if (!std::ofstream(png_path, std::ios::binary)) {
    throw std::runtime_error("cannot open " + png_path + " for writing");
  }
  const worlds::WorldConfig& c = world.config;
  MapMargins margins;
  margins.left_px = 70.0;
  margins.top_px = 100.0;
  margins.bottom_px = 70.0;
  const int width = 1800;
  const int height = MapView::HeightFor(world.bounds, width, margins, 420, 1800);
  Canvas canvas(width, height, Color{250, 250, 247, 255});
  const MapView view(world.bounds, width, height, margins);

  DrawOrchard(canvas, view, world);
  DrawRoute(canvas, view, world.route, kRoute);
  const Eigen::Vector2d lo = view.ToPixel(world.bounds.corner(Eigen::AlignedBox2d::TopLeft));
  const Eigen::Vector2d hi = view.ToPixel(world.bounds.corner(Eigen::AlignedBox2d::BottomRight));
  canvas.StrokeRect(lo.x(), lo.y(), hi.x(), hi.y(), Color{60, 60, 60, 255}, 1.0);

  // Title and subtitle.
  TextStyle title;
  title.scale = 3.0;
  title.color = kInk;
  canvas.DrawText(
      margins.left_px, 14,
      fmt::format("Orchard: {} rows x {} m, rows {} m apart, trees {} m apart, {} trees", c.rows,
                  Number(c.row_length_m), Number(c.row_spacing_m), Number(c.tree_spacing_m),
                  world.trees.size()),
      title);
  TextStyle sub;
  sub.scale = 2.0;
  sub.color = Color{70, 70, 70, 255};
  const double route_m = world.route.points.empty() ? 0.0 : world.route.points.back().s_m;
  canvas.DrawText(
      margins.left_px, 50,
      fmt::format("seed {}   canopy porosity {:.2f}   terrain bumps {:.2f} m / {} m, slope {} %   "
                  "route {} {:.0f} m from lane {}   origin {:.6f}, {:.6f}, {:.1f} m",
                  world.seed, c.canopy_porosity, c.terrain.amplitude_m,
                  Number(c.terrain.wavelength_m), Number(c.terrain.slope_pct),
                  world.route_config.route, route_m, world.route_config.start_row,
                  world.origin.lat_deg, world.origin.lon_deg, world.origin.alt_m),
      sub);

  // Legend, in the top margin on the right.
  TextStyle legend;
  legend.scale = 1.5;
  legend.color = kInk;
  double x = width - margins.right_px - 560;
  const double y = 78;
  canvas.DrawLine({x, y + 5}, {x + 26, y + 5}, kRoute, 2.5);
  canvas.DrawText(x + 32, y, "route", legend);
  x += 90;
  canvas.DrawDashedPolyline({{x, y + 5}, {x + 26, y + 5}}, kLane, 1.2, 7.0, 5.0);
  canvas.DrawText(x + 32, y, "lane centre", legend);
  x += 140;
  canvas.FillCircle({x + 8, y + 5}, 8, kCanopyFill);
  canvas.StrokeCircle({x + 8, y + 5}, 8, kCanopyEdge, 1.0);
  canvas.DrawText(x + 22, y, "canopy", legend);
  x += 95;
  canvas.FillCircle({x + 5, y + 5}, 2.5, kTrunk);
  canvas.DrawText(x + 14, y, "trunk", legend);
  x += 80;
  canvas.FillCircle({x + 5, y + 5}, 5, palette::kGreen);
  canvas.DrawText(x + 14, y, "start", legend);
  x += 75;
  canvas.FillRect(x + 1.5, y + 1.5, x + 8.5, y + 8.5, kInk);
  canvas.DrawText(x + 14, y, "end", legend);

  DrawScaleBar(canvas, view, margins.left_px, height - 18.0);
  DrawAxesHint(canvas, width - margins.right_px - 170, height - 14.0);
  canvas.WritePng(png_path);
}

}  // namespace reports
