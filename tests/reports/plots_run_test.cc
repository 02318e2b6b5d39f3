// Tests reports/plots_run: along-track / lateral split of a hand-made error, the error colour
// scale, and pixel properties of error_map.png, poses.png, track.png and rpe.png.
#include "reports/plots_run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "common/units.h"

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
