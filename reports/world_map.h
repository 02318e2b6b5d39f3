// Top-down orchard map (map.png) and its reusable pieces: the world -> pixel transform and the
// orchard layer that trajectory plots draw underneath.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

#include "reports/raster.h"
#include "worlds/world.h"

namespace reports {

struct MapMargins {
  double left_px = 50.0;
  double top_px = 90.0;
  double right_px = 50.0;
  double bottom_px = 80.0;
};

// Uniform-scale transform from orchard metres (x right, y up) into an image, fitting `bounds`
// into the image minus the margins, centred.
class MapView {
 public:
  MapView(const Eigen::AlignedBox2d& bounds_m, int width_px, int height_px, MapMargins margins);

  // Image size (height) that fits `bounds` at full width with these margins, clamped to
  // [min_height_px, max_height_px].
  static int HeightFor(const Eigen::AlignedBox2d& bounds_m,
                       int width_px,
                       MapMargins margins,
                       int min_height_px = 300,
                       int max_height_px = 2000);

  Eigen::Vector2d ToPixel(const Eigen::Vector2d& xy_m) const;
  Eigen::Vector2d ToWorld(const Eigen::Vector2d& pixel) const;
  double scale_px_per_m() const { return scale_; }
  int width_px() const { return width_; }
  int height_px() const { return height_; }
  const Eigen::AlignedBox2d& bounds_m() const { return bounds_; }
  // bounds_m() in pixels: the map's area of the image (where a figure clips its lines).
  Eigen::AlignedBox2d PixelBounds() const;
  const MapMargins& margins() const { return margins_; }

 private:
  Eigen::AlignedBox2d bounds_;
  int width_;
  int height_;
  MapMargins margins_;
  double scale_ = 1.0;
  Eigen::Vector2d offset_px_ = Eigen::Vector2d::Zero();
};

struct OrchardStyle {
  bool terrain = true;   // elevation tint, hill shading and contour hints
  bool lanes = true;     // dashed lane centre lines
  bool labels = true;    // row and lane numbers
  double opacity = 1.0;  // < 1 fades the orchard under trajectories
};

// Terrain, lanes, canopy outlines and trunks of `world` (no route, no decorations).
void DrawOrchard(Canvas& canvas,
                 const MapView& view,
                 const worlds::World& world,
                 const OrchardStyle& style = {});

// The route as a line with direction arrows every `arrow_every_m`, and a start marker.
void DrawRoute(Canvas& canvas,
               const MapView& view,
               const worlds::Route& route,
               Color color,
               double width_px = 2.5,
               double arrow_every_m = 12.0);

// Scale bar with a round length (1-2-5 steps) of about a sixth of the view, at (x, y) = its
// bottom-left corner in pixels.
void DrawScaleBar(Canvas& canvas, const MapView& view, double x_px, double y_px);

// Axes hint (orchard +x and +y arrows) with its origin at (x, y) in pixels.
void DrawAxesHint(Canvas& canvas, double x_px, double y_px);

// map.png: orchard, route, start marker, legend, scale bar, axes hint and a title with the
// orchard size. Throws std::runtime_error naming the path on I/O failure.
void DrawWorldMap(const worlds::World& world, const std::string& png_path);

}  // namespace reports
