// Canvas shapes: every shape is rendered into a coverage mask over its bounding box (exact
// distance-based anti-aliasing for strokes and discs, 4x vertical supersampling with exact
// horizontal spans for polygons) and blended once. PNG reading and writing with libpng.
#include "reports/raster.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace reports {

namespace {

// Coverage (0..1) of the pixels of a box of the canvas.
class Mask {
 public:
  // Coordinates far outside the canvas (or not numbers) give an empty or edge mask, never an
  // out-of-range cast.
  Mask(const Canvas& canvas, double x0, double y0, double x1, double y1) {
    x0_ = std::max(0, Pixel(std::floor(x0), canvas.width()));
    y0_ = std::max(0, Pixel(std::floor(y0), canvas.height()));
    const int x_end = std::min(canvas.width(), Pixel(std::ceil(x1), canvas.width()) + 1);
    const int y_end = std::min(canvas.height(), Pixel(std::ceil(y1), canvas.height()) + 1);
    w_ = std::max(0, x_end - x0_);
    h_ = std::max(0, y_end - y0_);
    cov_.assign(static_cast<std::size_t>(w_) * h_, 0.0f);
  }
  int x0() const { return x0_; }
  int y0() const { return y0_; }
  int w() const { return w_; }
  int h() const { return h_; }
  // v as a pixel index, clamped to [-1, n + 1]; NaN gives -1.
  static int Pixel(double v, int n) {
    if (!(v >= -1.0)) return -1;
    return v > n + 1.0 ? n + 1 : static_cast<int>(v);
  }
  float& At(int x, int y) { return cov_[static_cast<std::size_t>(y - y0_) * w_ + (x - x0_)]; }
  void Max(int x, int y, double c) {
    float& v = At(x, y);
    v = std::max(v, static_cast<float>(c));
  }
  void Composite(Canvas* canvas, Color color) const {
    for (int y = 0; y < h_; ++y) {
      for (int x = 0; x < w_; ++x) {
        const float c = cov_[static_cast<std::size_t>(y) * w_ + x];
        if (c > 0.0f) canvas->BlendPixel(x0_ + x, y0_ + y, color, std::min(1.0f, c));
      }
    }
  }

 private:
  int x0_ = 0, y0_ = 0, w_ = 0, h_ = 0;
  std::vector<float> cov_;
};

// Stroke coverage of segment a-b into the mask (max with what is there).
void StrokeSegment(const Eigen::Vector2d& a,
                   const Eigen::Vector2d& b,
                   double width_px,
                   Mask* mask) {
  const double half = 0.5 * std::max(width_px, 1.0);
  const double faint = std::min(width_px, 1.0);  // thinner than a pixel: lighter, not thinner
  const int x0 =
      std::max(mask->x0(), static_cast<int>(std::floor(std::min(a.x(), b.x()) - half - 1)));
  const int x1 = std::min(mask->x0() + mask->w() - 1,
                          static_cast<int>(std::ceil(std::max(a.x(), b.x()) + half + 1)));
  const int y0 =
      std::max(mask->y0(), static_cast<int>(std::floor(std::min(a.y(), b.y()) - half - 1)));
  const int y1 = std::min(mask->y0() + mask->h() - 1,
                          static_cast<int>(std::ceil(std::max(a.y(), b.y()) + half + 1)));
  const Eigen::Vector2d d = b - a;
  const double len2 = d.squaredNorm();
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const Eigen::Vector2d p(x + 0.5, y + 0.5);
      const double t = len2 > 0.0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
      const double dist = (a + t * d - p).norm();
      const double c = std::clamp(half + 0.5 - dist, 0.0, 1.0) * faint;
      if (c > 0.0) mask->Max(x, y, c);
    }
  }
}

// The canvas grown by `pad` pixels on every side: strokes are clipped to it before they are
// rasterised, so a point millions of pixels away costs no more than one at the edge.
Eigen::AlignedBox2d PaddedCanvas(const Canvas& canvas, double pad) {
  return Eigen::AlignedBox2d(Eigen::Vector2d(-pad, -pad),
                             Eigen::Vector2d(canvas.width() + pad, canvas.height() + pad));
}

Mask BoxMask(const Canvas& canvas, const std::vector<Eigen::Vector2d>& points, double pad) {
  Eigen::Vector2d lo = points.front(), hi = points.front();
  for (const Eigen::Vector2d& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return Mask(canvas, lo.x() - pad, lo.y() - pad, hi.x() + pad, hi.y() + pad);
}

}  // namespace

Color Color::WithAlpha(double opacity) const {
  Color c = *this;
  c.a = static_cast<std::uint8_t>(std::lround(std::clamp(opacity, 0.0, 1.0) * a));
  return c;
}

Color Color::Mix(const Color& other, double t) const {
  auto mix = [t](std::uint8_t u, std::uint8_t v) {
    return static_cast<std::uint8_t>(std::lround(u + (v - u) * std::clamp(t, 0.0, 1.0)));
  };
  return Color{mix(r, other.r), mix(g, other.g), mix(b, other.b), mix(a, other.a)};
}

Canvas::Canvas(int width, int height, Color background)
    : width_(std::max(1, width)), height_(std::max(1, height)) {
  rgba_.resize(static_cast<std::size_t>(width_) * height_ * 4);
  Clear(background);
}

Color Canvas::At(int x, int y) const {
  const std::size_t i = (static_cast<std::size_t>(y) * width_ + x) * 4;
  return Color{rgba_[i], rgba_[i + 1], rgba_[i + 2], rgba_[i + 3]};
}

void Canvas::Clear(Color color) {
  for (std::size_t i = 0; i < rgba_.size(); i += 4) {
    rgba_[i] = color.r;
    rgba_[i + 1] = color.g;
    rgba_[i + 2] = color.b;
    rgba_[i + 3] = color.a;
  }
}

void Canvas::SetPixel(int x, int y, Color color) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  std::uint8_t* p = &rgba_[(static_cast<std::size_t>(y) * width_ + x) * 4];
  p[0] = color.r;
  p[1] = color.g;
  p[2] = color.b;
  p[3] = color.a;
}

void Canvas::BlendPixel(int x, int y, Color color, double coverage) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  const double alpha = std::clamp(coverage, 0.0, 1.0) * color.a / 255.0;
  if (alpha <= 0.0) return;
  std::uint8_t* p = &rgba_[(static_cast<std::size_t>(y) * width_ + x) * 4];
  // "Over" compositing onto a possibly transparent destination.
  const double dst_a = p[3] / 255.0;
  const double out_a = alpha + dst_a * (1.0 - alpha);
  const std::uint8_t src[3] = {color.r, color.g, color.b};
  for (int k = 0; k < 3; ++k) {
    const double v = (src[k] * alpha + p[k] * dst_a * (1.0 - alpha)) / out_a;
    p[k] = static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 255.0)));
  }
  p[3] = static_cast<std::uint8_t>(std::lround(out_a * 255.0));
}

void Canvas::Blit(const Canvas& source, int x, int y) {
  for (int sy = 0; sy < source.height(); ++sy) {
    for (int sx = 0; sx < source.width(); ++sx) SetPixel(x + sx, y + sy, source.At(sx, sy));
  }
}

void Canvas::FillRect(double x0, double y0, double x1, double y1, Color color) {
  if (x1 < x0) std::swap(x0, x1);
  if (y1 < y0) std::swap(y0, y1);
  Mask mask(*this, x0, y0, x1, y1);
  for (int y = mask.y0(); y < mask.y0() + mask.h(); ++y) {
    const double cy = std::max(0.0, std::min(y + 1.0, y1) - std::max<double>(y, y0));
    for (int x = mask.x0(); x < mask.x0() + mask.w(); ++x) {
      const double cx = std::max(0.0, std::min(x + 1.0, x1) - std::max<double>(x, x0));
      mask.At(x, y) = static_cast<float>(cx * cy);
    }
  }
  mask.Composite(this, color);
}

void Canvas::StrokeRect(double x0, double y0, double x1, double y1, Color color, double width_px) {
  DrawPolyline({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, color, width_px, true);
}

void Canvas::DrawLine(const Eigen::Vector2d& p0,
                      const Eigen::Vector2d& p1,
                      Color color,
                      double width_px) {
  DrawPolyline({p0, p1}, color, width_px);
}

void Canvas::DrawPolyline(const std::vector<Eigen::Vector2d>& points,
                          Color color,
                          double width_px,
                          bool closed) {
  if (points.empty()) return;
  const Eigen::AlignedBox2d area = PaddedCanvas(*this, width_px + 2.0);
  std::vector<Eigen::Vector2d> clipped;  // the visible part of each segment, as pairs
  const auto add = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    double t0 = 0.0, t1 = 1.0;
    if (!ClipSegment(a, b, area, &t0, &t1)) return;
    clipped.push_back(a + t0 * (b - a));
    clipped.push_back(a + t1 * (b - a));
  };
  for (std::size_t i = 0; i + 1 < points.size(); ++i) add(points[i], points[i + 1]);
  if (points.size() == 1) add(points[0], points[0]);
  if (closed && points.size() > 2) add(points.back(), points.front());
  if (clipped.empty()) return;
  Mask mask = BoxMask(*this, clipped, width_px + 2.0);
  for (std::size_t i = 0; i + 1 < clipped.size(); i += 2) {
    StrokeSegment(clipped[i], clipped[i + 1], width_px, &mask);
  }
  mask.Composite(this, color);
}

void Canvas::DrawDashedPolyline(const std::vector<Eigen::Vector2d>& points,
                                Color color,
                                double width_px,
                                double dash_px,
                                double gap_px) {
  if (points.size() < 2 || dash_px <= 0.0) return;
  const Eigen::AlignedBox2d area = PaddedCanvas(*this, width_px + 2.0);
  std::vector<Eigen::Vector2d> visible;
  for (const Eigen::Vector2d& p : points)
    visible.push_back(p.cwiseMax(area.min()).cwiseMin(area.max()));
  Mask mask = BoxMask(*this, visible, width_px + 2.0);
  const double period = dash_px + std::max(0.0, gap_px);
  double phase = 0.0;  // arc length into the current period
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const Eigen::Vector2d a = points[i], d = points[i + 1] - points[i];
    const double len = d.norm();
    double t0 = 0.0, t1 = 1.0;
    if (!ClipSegment(points[i], points[i + 1], area, &t0, &t1)) {
      if (std::isfinite(len)) phase = std::fmod(phase + len, period);
      continue;
    }
    // The dashes keep their phase across the part outside the canvas.
    phase = std::fmod(phase + t0 * len, period);
    double s = t0 * len;
    const double end = t1 * len;
    while (s < end) {
      const bool on = phase < dash_px;
      const double step = std::min(end - s, (on ? dash_px : period) - phase);
      if (on) StrokeSegment(a + d * (s / len), a + d * ((s + step) / len), width_px, &mask);
      s += step;
      phase += step;
      if (phase >= period - 1e-12) phase = 0.0;
    }
    phase = std::fmod(phase + (len - end), period);
  }
  mask.Composite(this, color);
}

void Canvas::FillCircle(const Eigen::Vector2d& c, double radius_px, Color color) {
  Mask mask(*this, c.x() - radius_px - 1, c.y() - radius_px - 1, c.x() + radius_px + 1,
            c.y() + radius_px + 1);
  for (int y = mask.y0(); y < mask.y0() + mask.h(); ++y) {
    for (int x = mask.x0(); x < mask.x0() + mask.w(); ++x) {
      const double d = (Eigen::Vector2d(x + 0.5, y + 0.5) - c).norm();
      mask.At(x, y) = static_cast<float>(std::clamp(radius_px + 0.5 - d, 0.0, 1.0));
    }
  }
  mask.Composite(this, color);
}

void Canvas::StrokeCircle(const Eigen::Vector2d& c,
                          double radius_px,
                          Color color,
                          double width_px) {
  const double half = 0.5 * std::max(width_px, 1.0);
  const double faint = std::min(width_px, 1.0);
  const double reach = radius_px + half + 1;
  Mask mask(*this, c.x() - reach, c.y() - reach, c.x() + reach, c.y() + reach);
  for (int y = mask.y0(); y < mask.y0() + mask.h(); ++y) {
    for (int x = mask.x0(); x < mask.x0() + mask.w(); ++x) {
      const double d = (Eigen::Vector2d(x + 0.5, y + 0.5) - c).norm();
      mask.At(x, y) =
          static_cast<float>(std::clamp(half + 0.5 - std::abs(d - radius_px), 0.0, 1.0) * faint);
    }
  }
  mask.Composite(this, color);
}

void Canvas::FillPolygon(const std::vector<Eigen::Vector2d>& points, Color color) {
  if (points.size() < 3) return;
  Mask mask = BoxMask(*this, points, 1.0);
  constexpr int kSubRows = 4;
  std::vector<double> xs;
  for (int y = mask.y0(); y < mask.y0() + mask.h(); ++y) {
    for (int k = 0; k < kSubRows; ++k) {
      const double sy = y + (k + 0.5) / kSubRows;
      xs.clear();
      for (std::size_t i = 0; i < points.size(); ++i) {
        const Eigen::Vector2d& a = points[i];
        const Eigen::Vector2d& b = points[(i + 1) % points.size()];
        if ((a.y() <= sy) == (b.y() <= sy)) continue;
        xs.push_back(a.x() + (sy - a.y()) / (b.y() - a.y()) * (b.x() - a.x()));
      }
      std::sort(xs.begin(), xs.end());
      // Exact horizontal coverage of each inside span, 1/kSubRows per sub-row.
      for (std::size_t i = 0; i + 1 < xs.size(); i += 2) {
        const double xa = std::max<double>(xs[i], mask.x0());
        const double xb = std::min<double>(xs[i + 1], mask.x0() + mask.w());
        for (int x = static_cast<int>(std::floor(xa)); x < xb && x < mask.x0() + mask.w(); ++x) {
          const double overlap = std::min(x + 1.0, xb) - std::max<double>(x, xa);
          if (overlap > 0.0) mask.At(x, y) += static_cast<float>(overlap / kSubRows);
        }
      }
    }
  }
  mask.Composite(this, color);
}

void Canvas::DrawArrow(const Eigen::Vector2d& from,
                       const Eigen::Vector2d& to,
                       Color color,
                       double width_px,
                       double head_px) {
  const Eigen::Vector2d d = to - from;
  const double len = d.norm();
  if (len < 1e-9) return;
  const Eigen::Vector2d u = d / len, n(-u.y(), u.x());
  const double head = std::min(head_px, len);
  const Eigen::Vector2d base = to - head * u;
  if (len > head) DrawLine(from, base + 0.3 * head * u, color, width_px);
  FillPolygon({to, base + 0.45 * head * n, base - 0.45 * head * n}, color);
}

void Canvas::WritePng(const std::string& path, int compression) const {
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) throw std::runtime_error("cannot open " + path + " for writing");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  std::vector<png_bytep> rows(static_cast<std::size_t>(height_));
  for (int y = 0; y < height_; ++y) {
    rows[y] = const_cast<png_bytep>(&rgba_[static_cast<std::size_t>(y) * width_ * 4]);
  }
  bool ok = png != nullptr && info != nullptr;
  if (ok && setjmp(png_jmpbuf(png)) == 0) {
    png_init_io(png, file);
    png_set_compression_level(png, std::clamp(compression, 0, 9));
    png_set_IHDR(png, info, static_cast<png_uint_32>(width_), static_cast<png_uint_32>(height_), 8,
                 PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    png_write_image(png, rows.data());
    png_write_end(png, nullptr);
  } else {
    ok = false;
  }
  png_destroy_write_struct(&png, &info);
  const bool closed = std::fclose(file) == 0;
  if (!ok || !closed) throw std::runtime_error("cannot write PNG " + path);
}

Canvas ReadPng(const std::string& path) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&image, path.c_str()) == 0) {
    throw std::runtime_error("cannot read PNG " + path + ": " + image.message);
  }
  image.format = PNG_FORMAT_RGBA;
  Canvas canvas(static_cast<int>(image.width), static_cast<int>(image.height));
  std::vector<std::uint8_t> pixels(PNG_IMAGE_SIZE(image));
  if (png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr) == 0) {
    const std::string message = image.message;
    png_image_free(&image);
    throw std::runtime_error("cannot read PNG " + path + ": " + message);
  }
  for (int y = 0; y < canvas.height(); ++y) {
    for (int x = 0; x < canvas.width(); ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * canvas.width() + x) * 4;
      canvas.SetPixel(x, y, Color{pixels[i], pixels[i + 1], pixels[i + 2], pixels[i + 3]});
    }
  }
  return canvas;
}

bool ClipSegment(const Eigen::Vector2d& a,
                 const Eigen::Vector2d& b,
                 const Eigen::AlignedBox2d& box,
                 double* t0,
                 double* t1) {
  // Liang-Barsky: a + t (b - a) is inside the box where every edge's p t <= q.
  if (!a.allFinite() || !b.allFinite() || box.isEmpty()) return false;
  const Eigen::Vector2d d = b - a;
  double lo = 0.0, hi = 1.0;
  for (int axis = 0; axis < 2; ++axis) {
    const double p[2] = {-d[axis], d[axis]};
    const double q[2] = {a[axis] - box.min()[axis], box.max()[axis] - a[axis]};
    for (int k = 0; k < 2; ++k) {
      if (p[k] == 0.0) {
        if (q[k] < 0.0) return false;  // parallel to this edge and outside it
        continue;
      }
      const double t = q[k] / p[k];
      if (p[k] < 0.0) {
        lo = std::max(lo, t);
      } else {
        hi = std::min(hi, t);
      }
    }
  }
  if (lo > hi) return false;
  *t0 = lo;
  *t1 = hi;
  return true;
}

std::vector<std::vector<Eigen::Vector2d>> ClipPolyline(const std::vector<Eigen::Vector2d>& points,
                                                       const Eigen::AlignedBox2d& box) {
  std::vector<std::vector<Eigen::Vector2d>> runs;
  if (points.size() == 1 && points[0].allFinite() && box.contains(points[0]))
    runs.push_back(points);
  bool open = false;  // the last run ends where the previous segment left off, inside the box
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const Eigen::Vector2d& a = points[i];
    const Eigen::Vector2d& b = points[i + 1];
    double t0 = 0.0, t1 = 1.0;
    if (!ClipSegment(a, b, box, &t0, &t1)) {
      open = false;
      continue;
    }
    if (!open || t0 > 0.0) runs.push_back({a + t0 * (b - a)});
    runs.back().push_back(t1 < 1.0 ? Eigen::Vector2d(a + t1 * (b - a)) : b);
    open = t1 >= 1.0;
  }
  return runs;
}

}  // namespace reports
