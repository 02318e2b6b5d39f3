// Bitmap text on the canvas: stb_easy_font's glyph rectangles, scaled and anti-aliased.
#include <stb/stb_easy_font.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "reports/raster.h"

namespace reports {

namespace {

// stb_easy_font vertex: x, y, z floats and 4 colour bytes.
struct FontVertex {
  float x, y, z;
  unsigned char color[4];
};

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream stream(text);
  std::string line;
  while (std::getline(stream, line)) lines.push_back(line);
  if (lines.empty()) lines.emplace_back();
  return lines;
}

constexpr double kLineHeight = 12.0;  // stb_easy_font line advance, font pixels
constexpr double kGlyphHeight = 9.0;  // cap height plus descender, font pixels

double LineWidth(const std::string& line) {
  if (line.empty()) return 0.0;
  std::string copy = line;
  // stb_easy_font_width counts one trailing spacing column.
  return std::max(0, stb_easy_font_width(copy.data()) - 1);
}

}  // namespace

Eigen::Vector2d TextSize(const std::string& text, double scale) {
  const std::vector<std::string> lines = Lines(text);
  double width = 0.0;
  for (const std::string& line : lines) width = std::max(width, LineWidth(line));
  const double height = static_cast<double>(lines.size() - 1) * kLineHeight + kGlyphHeight;
  return Eigen::Vector2d(width * scale, height * scale);
}

Eigen::Vector4d Canvas::DrawText(double x,
                                 double y,
                                 const std::string& text,
                                 const TextStyle& style) {
  const Eigen::Vector2d size = TextSize(text, style.scale);
  const double left = style.align == TextAlign::kLeft     ? x
                      : style.align == TextAlign::kCentre ? x - 0.5 * size.x()
                                                          : x - size.x();
  const double pad = style.background ? style.padding_px : 0.0;
  const Eigen::Vector4d box(left - pad, y - pad, left + size.x() + pad, y + size.y() + pad);
  if (style.background) {
    FillRect(box[0], box[1], box[2], box[3], style.background_color);
    if (style.border_color.a > 0)
      StrokeRect(box[0], box[1], box[2], box[3], style.border_color, 1.0);
  }

  // Glyph quads, line by line (aligned per line), into one coverage mask blended once.
  const std::vector<std::string> lines = Lines(text);
  std::vector<FontVertex> quads(4096);
  // Coverage over the text box (plus a margin for glyphs reaching past the nominal height).
  const int bx0 = std::max(0, static_cast<int>(std::floor(left - 2.0 * style.scale)));
  const int by0 = std::max(0, static_cast<int>(std::floor(y - 2.0 * style.scale)));
  const int bx1 =
      std::min(width() - 1, static_cast<int>(std::ceil(left + size.x() + 2.0 * style.scale)));
  const int by1 =
      std::min(height() - 1, static_cast<int>(std::ceil(y + size.y() + 4.0 * style.scale)));
  if (bx1 < bx0 || by1 < by0) return box;
  const int bw = bx1 - bx0 + 1;
  std::vector<float> cov(static_cast<std::size_t>(bw) * (by1 - by0 + 1), 0.0f);
  for (std::size_t li = 0; li < lines.size(); ++li) {
    std::string line = lines[li];
    if (line.empty()) continue;
    const double line_w = LineWidth(line) * style.scale;
    const double lx = style.align == TextAlign::kLeft     ? left
                      : style.align == TextAlign::kCentre ? left + 0.5 * (size.x() - line_w)
                                                          : left + size.x() - line_w;
    const double ly = y + static_cast<double>(li) * kLineHeight * style.scale;
    const int n = stb_easy_font_print(0.0f, 0.0f, line.data(), nullptr, quads.data(),
                                      static_cast<int>(quads.size() * sizeof(FontVertex)));
    for (int q = 0; q < n; ++q) {
      const FontVertex* v = &quads[static_cast<std::size_t>(q) * 4];
      const double qx0 = lx + v[0].x * style.scale, qy0 = ly + v[0].y * style.scale;
      const double qx1 = lx + v[2].x * style.scale, qy1 = ly + v[2].y * style.scale;
      const int px0 = std::max(bx0, static_cast<int>(std::floor(qx0)));
      const int py0 = std::max(by0, static_cast<int>(std::floor(qy0)));
      const int px1 = std::min(bx1, static_cast<int>(std::ceil(qx1)));
      const int py1 = std::min(by1, static_cast<int>(std::ceil(qy1)));
      for (int py = py0; py <= py1; ++py) {
        const double cy = std::max(0.0, std::min(py + 1.0, qy1) - std::max<double>(py, qy0));
        for (int px = px0; px <= px1; ++px) {
          const double cx = std::max(0.0, std::min(px + 1.0, qx1) - std::max<double>(px, qx0));
          float& c = cov[static_cast<std::size_t>(py - by0) * bw + (px - bx0)];
          c = std::min(1.0f, c + static_cast<float>(cx * cy));
        }
      }
    }
  }
  for (int py = by0; py <= by1; ++py) {
    for (int px = bx0; px <= bx1; ++px) {
      const float c = cov[static_cast<std::size_t>(py - by0) * bw + (px - bx0)];
      if (c > 0.0f) BlendPixel(px, py, style.color, c);
    }
  }
  return box;
}

}  // namespace reports
