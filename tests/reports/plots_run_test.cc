// Tests reports/plots_run: along-track / lateral split of a hand-made error, the error colour
// scale, and pixel properties of error_map.png, poses.png, track.png and rpe.png.
#include "reports/plots_run.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "common/units.h"
#include "reports/plots.h"

using glio::units::kPi;

namespace reports {
namespace {

// Truth along +y (yaw 90 deg) at 1 m/s, 10 Hz; the estimate 0.3 m ahead and 0.2 m to the right.
std::pair<Trajectory, Trajectory> AlongY() {
  Trajectory gt, est;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()));
  for (int i = 0; i <= 200; ++i) {
    const double t = 0.1 * i;
    gt.Push(t, Eigen::Vector3d(0.0, t, 0.0), q);
    est.Push(t, Eigen::Vector3d(0.2, t + 0.3, 0.0), q);
  }
  return {gt, est};
}

TEST(PlotsRun, AlongTrackAndLateralOfAKnownOffset) {
  const auto [gt, est] = AlongY();
  const TrackError e = ComputeTrackError(gt, est);
  ASSERT_EQ(e.t_s.size(), 201u);
  for (std::size_t i = 0; i < e.t_s.size(); ++i) {
    EXPECT_NEAR(e.along_m[i], 0.3, 1e-9) << i;
    EXPECT_NEAR(e.lateral_m[i], -0.2, 1e-9) << i;  // +x is to the right of +y: negative
    EXPECT_NEAR(e.norm_m[i], std::sqrt(0.13), 1e-9) << i;
  }
}

TEST(PlotsRun, ErrorColourRunsFromBlueToRed) {
  const Color lo = ErrorColor(0.0, 1.0);
  const Color hi = ErrorColor(1.0, 1.0);
  EXPECT_GT(lo.b, lo.r);
  EXPECT_GT(hi.r, hi.b);
  EXPECT_EQ(ErrorColor(5.0, 1.0).r, hi.r);  // clamped
}

// Pixels of `c` close to `colour` (within 40 per channel).
int CountNear(const Canvas& c, Color colour) {
  int n = 0;
  for (int y = 0; y < c.height(); ++y) {
    for (int x = 0; x < c.width(); ++x) {
      const Color p = c.At(x, y);
      if (std::abs(p.r - colour.r) < 40 && std::abs(p.g - colour.g) < 40 &&
          std::abs(p.b - colour.b) < 40)
        ++n;
    }
  }
  return n;
}

TEST(PlotsRun, FiguresShowTheErrorsAndTheBoxes) {
  auto [gt, est] = AlongY();
  // The last quarter drifts 1 m to the side: the map's worst colour must appear, red.
  for (std::size_t i = 150; i < est.size(); ++i)
    est.position_m[i].x() += 0.02 * static_cast<double>(i - 150);
  RunFigures f;
  f.title = "test";
  f.truth = gt;
  f.estimates = {{"glio", est}};
  RunReport report;
  ModeReport m;
  m.rpe_segments = {{10.0, 5, 0.1, 0.2, 0.3, 0.4, 0.6}};
  report.runs.emplace_back("glio", m);
  f.report = &report;
  const Canvas map = RenderErrorMap(f);
  EXPECT_GT(CountNear(map, ErrorColor(1.0, 1.0)), 50);
  EXPECT_GT(CountNear(map, ErrorColor(0.0, 1.0)), 50);
  const Canvas poses = RenderPoses(f);
  EXPECT_GT(CountNear(poses, Color{31, 120, 181, 255}), 500);  // glio's lines
  const Canvas track = RenderTrack(f);
  EXPECT_GT(CountNear(track, Color{31, 120, 181, 255}), 500);
  const Canvas rpe = RenderRpeBoxes(f);
  EXPECT_GT(CountNear(rpe, Color{31, 120, 181, 255}), 200);  // the box outline and median

  const std::string dir = (std::filesystem::temp_directory_path() / "glio_plots_run").string();
  std::filesystem::create_directories(dir);
  WriteRunFigures(f, dir);
  for (const char* png : {"error_map.png", "poses.png", "track.png", "rpe.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + png)) << png;
  }
}

// Rows y0..y1 of `c` that hold a pixel near `colour`: the last such row minus the first (0 when
// none).
int RowSpan(const Canvas& c, Color colour, int y0, int y1) {
  int top = y1, bottom = y0;
  for (int y = y0; y < y1 && y < c.height(); ++y) {
    for (int x = 0; x < c.width(); ++x) {
      const Color p = c.At(x, y);
      if (std::abs(p.r - colour.r) < 20 && std::abs(p.g - colour.g) < 20 &&
          std::abs(p.b - colour.b) < 20) {
        top = std::min(top, y);
        bottom = std::max(bottom, y);
      }
    }
  }
  return std::max(0, bottom - top);
}

// A mode far off the others (gnss dead-reckoning an outage: 500 m against glio's 0.1 m) is drawn
// off every figure's scale, so glio stays readable: the maps keep the truth's bounds and colour
// glio's worst error red, and glio's error spans the track, pose and RPE panels.
TEST(PlotsRun, AModeFarOffTheOthersLeavesTheFiguresReadable) {
  Trajectory gt = AlongY().first;
  Trajectory glio = gt, gnss = gt;
  for (std::size_t i = 0; i < gt.size(); ++i) {
    glio.position_m[i].x() += 0.0005 * static_cast<double>(i);  // 0 -> 0.1 m to the right
    if (i > 100) gnss.position_m[i].x() += 0.05 * std::pow(static_cast<double>(i - 100), 2.0);
  }
  RunFigures alone;
  alone.title = "glio alone";
  alone.truth = gt;
  alone.estimates = {{"glio", glio}};
  RunFigures both = alone;
  both.title = "glio and gnss";
  both.estimates.emplace_back("gnss", gnss);
  RunReport report;
  ModeReport g, n;
  g.rpe_segments = {{10.0, 5, 0.1, 0.2, 0.3, 0.4, 0.6}};
  n.rpe_segments = {{10.0, 5, 10.0, 50.0, 100.0, 200.0, 400.0}};
  report.runs = {{"glio", g}, {"gnss", n}};
  both.report = &report;
  const Color blue{31, 120, 181, 255};

  // error_map.png: one panel per mode, each as tall as glio's alone (the same bounds), glio's
  // worst error red on its own panel.
  const Canvas map_alone = RenderErrorMap(alone);
  const Canvas map = RenderErrorMap(both);
  const int panel_h = (map.height() - 160) / 2;
  EXPECT_EQ(panel_h, map_alone.height() - 160);
  int red = 0;
  const Color worst = ErrorColor(1.0, 1.0);
  for (int y = 70; y < 70 + panel_h; ++y) {  // glio's panel
    for (int x = 0; x < map.width(); ++x) {
      const Color p = map.At(x, y);
      red += std::abs(p.r - worst.r) < 30 && std::abs(p.g - worst.g) < 30 &&
             std::abs(p.b - worst.b) < 30;
    }
  }
  EXPECT_GT(red, 50);

  // trajectory.png: the same map as without gnss.
  TrajectoryPlot tp;
  tp.truth = gt;
  tp.estimates = alone.estimates;
  const int height_alone = RenderTrajectory(tp).height();
  tp.estimates = both.estimates;
  EXPECT_EQ(RenderTrajectory(tp).height(), height_alone);

  // track.png: glio's lateral error (0 -> -0.1 m) spans the lower panel (rows 505-830).
  EXPECT_GT(RowSpan(RenderTrack(both), blue, 505, 830), 150);
  // poses.png: glio's x (0 -> 0.1 m) spans the x panel (rows 100-281).
  EXPECT_GT(RowSpan(RenderPoses(both), blue, 100, 282), 100);
  // rpe.png: glio's whisker (0.1 -> 0.6 m) spans most of the panel (rows 110-620).
  EXPECT_GT(RowSpan(RenderRpeBoxes(both), blue, 110, 620), 250);
}

TEST(PlotsRun, NoTruthDrawsWithoutErrors) {
  // A replay of a recording without truth: the estimate alone, nothing to colour.
  RunFigures f;
  f.title = "no truth";
  f.estimates = {{"glio", AlongY().second}};
  EXPECT_GT(RenderErrorMap(f).width(), 0);
  EXPECT_GT(RenderPoses(f).width(), 0);
  EXPECT_GT(RenderTrack(f).width(), 0);
}

}  // namespace
}  // namespace reports
