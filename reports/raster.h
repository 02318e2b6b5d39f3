// A small RGBA raster for the report images (map.png, trajectory.png, errors.png, ...):
// anti-aliased shapes with alpha blending, bitmap text (stb_easy_font) and PNG I/O (libpng).
// Pixel coordinates: x right, y down, pixel (i, j) covers [i, i + 1) x [j, j + 1).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

namespace reports {

struct Color {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  std::uint8_t a = 255;

  // The same colour with alpha = opacity (0..1) times its own alpha.
  Color WithAlpha(double opacity) const;
  // Linear mix towards `other` by t (0 = this, 1 = other), alpha included.
  Color Mix(const Color& other, double t) const;
  bool operator==(const Color& o) const { return r == o.r && g == o.g && b == o.b && a == o.a; }
  bool operator!=(const Color& o) const { return !(*this == o); }
};

// A small palette (colour-blind friendly Okabe-Ito hues plus greys).
namespace palette {
inline constexpr Color kWhite{255, 255, 255, 255};
inline constexpr Color kBlack{0, 0, 0, 255};
inline constexpr Color kGrey{128, 128, 128, 255};
inline constexpr Color kLightGrey{215, 215, 215, 255};
inline constexpr Color kOrange{230, 159, 0, 255};
inline constexpr Color kSkyBlue{86, 180, 233, 255};
inline constexpr Color kGreen{0, 158, 115, 255};
inline constexpr Color kYellow{240, 228, 66, 255};
inline constexpr Color kBlue{0, 114, 178, 255};
inline constexpr Color kVermillion{213, 94, 0, 255};
inline constexpr Color kPurple{204, 121, 167, 255};
}  // namespace palette

enum class TextAlign { kLeft, kCentre, kRight };

struct TextStyle {
  double scale = 2.0;  // stb_easy_font pixels -> image pixels (2-3 reads well)
  Color color = palette::kBlack;
  TextAlign align = TextAlign::kLeft;
  bool background = false;  // draw a box behind the text
  Color background_color{255, 255, 255, 220};
  Color border_color{0, 0, 0, 0};  // transparent: no border
  double padding_px = 4.0;
};

class Canvas {
 public:
  Canvas(int width, int height, Color background = palette::kWhite);

  int width() const { return width_; }
  int height() const { return height_; }
  // RGBA bytes, row by row from the top.
  const std::vector<std::uint8_t>& rgba() const { return rgba_; }
  Color At(int x, int y) const;

  void Clear(Color color);
  // Replaces pixel (x, y) (no blending); ignores pixels outside the canvas.
  void SetPixel(int x, int y, Color color);
  // Blends `color` over pixel (x, y) with weight coverage (0..1) times color.a; ignores pixels
  // outside the canvas.
  void BlendPixel(int x, int y, Color color, double coverage = 1.0);

  // Shapes. Widths are in pixels; every shape is blended once per pixel (no double-darkening
  // where polyline segments meet).
  void FillRect(double x0, double y0, double x1, double y1, Color color);
  // Copies `source` with its top-left corner at (x, y), clipped to this canvas.
  void Blit(const Canvas& source, int x, int y);
  void StrokeRect(double x0, double y0, double x1, double y1, Color color, double width_px = 1.0);
  void DrawLine(const Eigen::Vector2d& p0,
                const Eigen::Vector2d& p1,
                Color color,
                double width_px = 1.0);
  void DrawPolyline(const std::vector<Eigen::Vector2d>& points,
                    Color color,
                    double width_px = 1.0,
                    bool closed = false);
  void DrawDashedPolyline(const std::vector<Eigen::Vector2d>& points,
                          Color color,
                          double width_px,
                          double dash_px,
                          double gap_px);
  void FillCircle(const Eigen::Vector2d& centre, double radius_px, Color color);
  void StrokeCircle(const Eigen::Vector2d& centre,
                    double radius_px,
                    Color color,
                    double width_px = 1.0);
  // Even-odd fill of a simple or self-intersecting polygon.
  void FillPolygon(const std::vector<Eigen::Vector2d>& points, Color color);
  // Line from `from` to `to` with a filled triangular head of length head_px at `to`.
  void DrawArrow(const Eigen::Vector2d& from,
                 const Eigen::Vector2d& to,
                 Color color,
                 double width_px,
                 double head_px);

  // Text with its top-left corner at (x, y) (top-centre / top-right for the other alignments);
  // '\n' starts a new line. Returns the box it covered (including the background padding) as
  // (x0, y0, x1, y1).
  Eigen::Vector4d DrawText(double x, double y, const std::string& text, const TextStyle& style);

  // Writes an 8-bit RGBA PNG (zlib level `compression`, 0-9). The bytes depend only on the
  // pixels and the level. Throws std::runtime_error naming the path on failure.
  void WritePng(const std::string& path, int compression = 6) const;

 private:
  int width_;
  int height_;
  std::vector<std::uint8_t> rgba_;
};

// The part of segment a-b inside `box` (Liang-Barsky): a + t (b - a) for t in [*t0, *t1], within
// [0, 1]. False when the segment misses the box or an end is not finite.
bool ClipSegment(const Eigen::Vector2d& a,
                 const Eigen::Vector2d& b,
                 const Eigen::AlignedBox2d& box,
                 double* t0,
                 double* t1);
// The runs of `points` inside `box`: a polyline that leaves the box and comes back is two runs,
// each ending on the box's edge where it crosses it.
std::vector<std::vector<Eigen::Vector2d>> ClipPolyline(const std::vector<Eigen::Vector2d>& points,
                                                       const Eigen::AlignedBox2d& box);

// Width and height in pixels of `text` drawn at `scale` (without background padding).
Eigen::Vector2d TextSize(const std::string& text, double scale);

// Reads a PNG into a canvas (any colour type, converted to 8-bit RGBA). Throws
// std::runtime_error naming the path if the file is missing or not a PNG.
Canvas ReadPng(const std::string& path);

}  // namespace reports
