// Tests the RGBA canvas: blending, anti-aliased shapes, text and the PNG round trip.
#include "reports/raster.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "common/units.h"

using glio::units::kPi;

namespace reports {
namespace {

int CountNonBackground(const Canvas& c, Color background) {
  int n = 0;
  for (int y = 0; y < c.height(); ++y) {
    for (int x = 0; x < c.width(); ++x) n += c.At(x, y) != background;
  }
  return n;
}

std::string ReadPngBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

TEST(RasterTest, BlendingMixesColoursByAlpha) {
  Canvas c(4, 4, palette::kWhite);
  c.BlendPixel(1, 1, palette::kBlack, 0.5);
  EXPECT_NEAR(c.At(1, 1).r, 128, 1);
  c.BlendPixel(2, 2, Color{255, 0, 0, 255}.WithAlpha(0.25));
  EXPECT_EQ(c.At(2, 2).r, 255);
  EXPECT_NEAR(c.At(2, 2).g, 191, 1);
  c.BlendPixel(-1, 7, palette::kBlack);  // outside: ignored
  EXPECT_EQ(c.At(0, 0), palette::kWhite);
}

TEST(RasterTest, FilledShapesCoverTheirArea) {
  Canvas c(200, 200, palette::kWhite);
  c.FillCircle({100.0, 100.0}, 30.0, palette::kBlack);
  // Area of a disc, counted with fractional coverage.
  double covered = 0.0;
  for (int y = 0; y < 200; ++y) {
    for (int x = 0; x < 200; ++x) covered += (255 - c.At(x, y).r) / 255.0;
  }
  EXPECT_NEAR(covered, kPi * 30.0 * 30.0, 30.0);
  EXPECT_EQ(c.At(100, 100), palette::kBlack);
  EXPECT_EQ(c.At(100, 140), palette::kWhite);

  Canvas p(100, 100, palette::kWhite);
  p.FillPolygon({{10, 10}, {90, 10}, {10, 90}}, palette::kBlack);  // area 3200
  double area = 0.0;
  for (int y = 0; y < 100; ++y) {
    for (int x = 0; x < 100; ++x) area += (255 - p.At(x, y).r) / 255.0;
  }
  EXPECT_NEAR(area, 3200.0, 20.0);
}

TEST(RasterTest, LinesHaveTheirWidthAndPolylineJointsAreBlendedOnce) {
  Canvas c(100, 100, palette::kWhite);
  c.DrawLine({10.0, 50.0}, {90.0, 50.0}, palette::kBlack, 4.0);
  int dark = 0;
  for (int y = 0; y < 100; ++y) dark += c.At(50, y).r < 128;
  EXPECT_EQ(dark, 4);
  // A semi-transparent polyline doubling back on itself darkens each pixel only once.
  Canvas d(100, 100, palette::kWhite);
  d.DrawPolyline({{10, 20}, {90, 20}, {10, 20.5}}, palette::kBlack.WithAlpha(0.5), 3.0);
  EXPECT_NEAR(d.At(50, 20).r, 128, 2);
}

TEST(RasterTest, DashedLinesLeaveGaps) {
  Canvas c(120, 20, palette::kWhite);
  c.DrawDashedPolyline({{0, 10}, {120, 10}}, palette::kBlack, 2.0, 10.0, 10.0);
  EXPECT_LT(c.At(5, 10).r, 100);
  EXPECT_EQ(c.At(15, 10), palette::kWhite);
  EXPECT_LT(c.At(25, 10).r, 100);
}

// A line to a point far off the canvas (an estimate that diverged: 1e12 px at map scale) is
// drawn where it crosses the canvas, on the same pixels as the line to its edge, and a dashed
// line keeps its dash phase across the part cut away.
TEST(RasterTest, StrokesFarOffTheCanvasAreClippedToIt) {
  Canvas far(100, 100, palette::kWhite);
  far.DrawLine({50.0, 50.0}, {50.0 + 1e12, 50.0}, palette::kBlack, 3.0);
  Canvas near(100, 100, palette::kWhite);
  near.DrawLine({50.0, 50.0}, {105.0, 50.0}, palette::kBlack, 3.0);
  EXPECT_EQ(far.rgba(), near.rgba());
  EXPECT_LT(far.At(99, 50).r, 128);
  // Both ends far off, crossing the canvas: drawn across it.
  Canvas across(100, 100, palette::kWhite);
  across.DrawPolyline({{-1e12, 20.0}, {1e12, 20.0}, {1e12, 1e12}}, palette::kBlack, 2.0);
  EXPECT_LT(across.At(0, 20).r, 128);
  EXPECT_LT(across.At(99, 20).r, 128);
  EXPECT_EQ(across.At(50, 60), palette::kWhite);
  // Dashes from x = -1e6 px: the period is 20 px, so the canvas shows the same dashes as a line
  // from x = -20.
  Canvas dashed_far(120, 20, palette::kWhite);
  dashed_far.DrawDashedPolyline({{-1e6, 10}, {120, 10}}, palette::kBlack, 2.0, 10.0, 10.0);
  Canvas dashed(120, 20, palette::kWhite);
  dashed.DrawDashedPolyline({{-20, 10}, {120, 10}}, palette::kBlack, 2.0, 10.0, 10.0);
  EXPECT_EQ(dashed_far.rgba(), dashed.rgba());
  EXPECT_LT(dashed.At(5, 10).r, 100);
  EXPECT_EQ(dashed.At(15, 10), palette::kWhite);
  // A circle far off draws nothing.
  Canvas circle(50, 50, palette::kWhite);
  circle.FillCircle({-1e15, 3e15}, 5.0, palette::kBlack);
  EXPECT_EQ(CountNonBackground(circle, palette::kWhite), 0);
}

// A polyline that leaves a box and comes back is two runs, each ending on the box's edge.
TEST(RasterTest, ClipPolylineSplitsAtTheBoxEdges) {
  const Eigen::AlignedBox2d box(Eigen::Vector2d(0, 0), Eigen::Vector2d(10, 10));
  const auto runs = ClipPolyline({{2, 5}, {4, 5}, {20, 5}, {20, 8}, {6, 8}, {5, 9}}, box);
  ASSERT_EQ(runs.size(), 2u);
  ASSERT_EQ(runs[0].size(), 3u);
  EXPECT_TRUE(runs[0][1].isApprox(Eigen::Vector2d(4, 5)));
  EXPECT_TRUE(runs[0][2].isApprox(Eigen::Vector2d(10, 5)));
  ASSERT_EQ(runs[1].size(), 3u);
  EXPECT_TRUE(runs[1][0].isApprox(Eigen::Vector2d(10, 8)));
  EXPECT_TRUE(runs[1][2].isApprox(Eigen::Vector2d(5, 9)));
  // Wholly outside, or through a non-finite point: nothing of it.
  EXPECT_TRUE(ClipPolyline({{20, 20}, {30, 5}}, box).empty());
  EXPECT_TRUE(ClipPolyline({{5, 5}, {std::nan(""), 5}}, box).empty());
  // A segment crossing the box with both ends outside.
  const auto crossing = ClipPolyline({{-5, 5}, {15, 5}}, box);
  ASSERT_EQ(crossing.size(), 1u);
  EXPECT_TRUE(crossing[0][0].isApprox(Eigen::Vector2d(0, 5)));
  EXPECT_TRUE(crossing[0][1].isApprox(Eigen::Vector2d(10, 5)));
}

TEST(RasterTest, TextDrawsPixelsInsideItsExtent) {
  Canvas c(300, 80, palette::kWhite);
  TextStyle style;
  style.scale = 3.0;
  const Eigen::Vector2d size = TextSize("Orchard 42", 3.0);
  EXPECT_GT(size.x(), 100.0);
  EXPECT_NEAR(size.y(), 27.0, 1e-9);
  const Eigen::Vector4d box = c.DrawText(10, 20, "Orchard 42", style);
  EXPECT_GT(CountNonBackground(c, palette::kWhite), 300);
  for (int y = 0; y < c.height(); ++y) {
    for (int x = 0; x < c.width(); ++x) {
      if (c.At(x, y) == palette::kWhite) continue;
      EXPECT_GE(x, box[0] - 1);
      EXPECT_LE(x, box[2] + 1);
      EXPECT_GE(y, box[1] - 1);
      EXPECT_LE(y, box[3] + 3 * 3);
    }
  }
  EXPECT_GT(TextSize("a\nb", 2.0).y(), TextSize("a", 2.0).y());
  Canvas boxed(300, 80, palette::kWhite);
  style.background = true;
  style.background_color = Color{200, 0, 0, 255};
  boxed.DrawText(150, 20, "x",
                 TextStyle{style.scale, palette::kBlack, TextAlign::kCentre, true,
                           Color{200, 0, 0, 255}, Color{0, 0, 0, 0}, 4.0});
  EXPECT_EQ(boxed.At(150, 18), (Color{200, 0, 0, 255}));
}

TEST(RasterTest, PngRoundTripKeepsSizeAndPixelsAndBytesAreDeterministic) {
  Canvas c(37, 23, palette::kWhite);
  c.FillCircle({18.0, 11.0}, 8.0, palette::kBlue);
  c.SetPixel(0, 0, Color{1, 2, 3, 4});
  const std::string a = std::string(GLIO_BINARY_DIR) + "/raster_test_a.png";
  const std::string b = std::string(GLIO_BINARY_DIR) + "/raster_test_b.png";
  c.WritePng(a);
  c.WritePng(b);
  EXPECT_EQ(ReadPngBytes(a), ReadPngBytes(b));
  const Canvas back = ReadPng(a);
  ASSERT_EQ(back.width(), 37);
  ASSERT_EQ(back.height(), 23);
  EXPECT_EQ(back.rgba(), c.rgba());
  EXPECT_THROW(c.WritePng("/nonexistent-dir/x.png"), std::runtime_error);
  EXPECT_THROW(ReadPng("/nonexistent-dir/x.png"), std::runtime_error);
  std::remove(a.c_str());
  std::remove(b.c_str());
}

}  // namespace
}  // namespace reports
