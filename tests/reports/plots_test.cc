// Tests reports/plots, html and run_folder: every figure renders with the expected colours
// where the data is, deterministically; the run folder round-trips and its page is
// self-contained.
#include "reports/plots.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/units.h"
#include "reports/html.h"
#include "reports/run_folder.h"

using glio::units::kPi;

namespace reports {
namespace {

namespace fs = std::filesystem;

// A hand-built orchard: 3 tree rows 3.5 m apart along x (0..40 m), 2 lanes between them.
worlds::World SmallWorld() {
  worlds::World w;
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k <= 33; ++k) {
      worlds::Tree t;
      t.row = r;
      t.base_m = Eigen::Vector3d(1.2 * k, 3.5 * r, 0.0);
      w.trees.push_back(t);
    }
  }
  for (int l = 0; l < 2; ++l) {
    worlds::Lane lane;
    lane.index = l;
    lane.centre_line = {{0.0, 3.5 * l + 1.75}, {40.0, 3.5 * l + 1.75}};
    w.lanes.push_back(lane);
  }
  w.bounds = Eigen::AlignedBox2d(Eigen::Vector2d(-10, -8), Eigen::Vector2d(50, 15));
  w.terrain.x0_m = -10;
  w.terrain.y0_m = -8;
  w.terrain.nx = 2;
  w.terrain.ny = 2;
  w.terrain.resolution_m = 60;
  w.terrain.z_m = {0, 0, 0, 0};
  return w;
}

// A serpentine through both lanes at 10 Hz with an estimate drifting during an outage.
RunFolder SampleRun() {
  RunFolder run;
  run.report.scenario = "plots_test";
  run.report.seed = 3;
  Trajectory est_glio, est_lio;
  for (int i = 0; i <= 900; ++i) {
    const double t = 0.1 * i;
    Eigen::Vector3d p;
    if (t < 40) {
      p = {t, 1.75, 0};
    } else if (t < 45) {
      const double a = (t - 40) / 5 * kPi;
      p = {40 + 1.75 * std::sin(a), 3.5 - 1.75 * std::cos(a), 0};
    } else {
      p = {40 - (t - 45), 5.25, 0};
    }
    run.truth.Push(t, p, Eigen::Quaterniond::Identity());
    const double drift = (t > 20 && t < 35) ? 0.04 * (t - 20) : 0.0;
    est_glio.Push(t, p + Eigen::Vector3d(0, 0.3 * drift, 0), Eigen::Quaterniond::Identity());
    est_lio.Push(t, p + Eigen::Vector3d(0.2 * drift, 1.2 * drift, 0),
                 Eigen::Quaterniond::Identity());
    if (i % 2 == 0) {
      const std::string state = (t > 20 && t < 35) ? "none" : (t > 60 ? "float" : "fixed");
      if (state != "none")
        run.gnss.push_back(GnssPoint{t, p + Eigen::Vector3d(0.03, -0.02, 0), state, 1});
    }
    for (const char* mode : {"glio", "lio"}) {
      const Trajectory& e = std::string(mode) == "glio" ? est_glio : est_lio;
      ErrorRow row;
      row.mode = mode;
      row.t_s = t;
      row.trans_err_m = (e.position_m.back() - p).norm();
      row.rot_err_deg = 0.1 * row.trans_err_m;
      row.gnss_state = (t > 20 && t < 35) ? "none" : (t > 60 ? "float" : "fixed");
      run.errors.push_back(row);
    }
  }
  run.estimates = {{"glio", est_glio}, {"lio", est_lio}};
  ModeReport m;
  OutageScore o;
  o.start_s = 20;
  o.duration_s = 15;
  o.recovery_s = 1.5;
  m.gnss_outages = {o};
  run.report.runs.emplace_back("glio", m);
  m.row_switches.count = 1;
  m.row_switches.events.push_back(RowSwitchEvent{33.0, 35.0, 0, 1, false});
  m.gnss_outages[0].recovery_s.reset();
  run.report.runs.emplace_back("lio", m);
  return run;
}

// Whether pixel p is within `tol` of colour c in each channel (ignoring alpha).
bool NearColour(Color p, Color c, int tol = 12) {
  return std::abs(p.r - c.r) <= tol && std::abs(p.g - c.g) <= tol && std::abs(p.b - c.b) <= tol;
}

// Pixels of `canvas` within `tol` of colour c (ignoring alpha).
int CountColour(const Canvas& canvas, Color c, int tol = 12) {
  int n = 0;
  for (int y = 0; y < canvas.height(); ++y) {
    for (int x = 0; x < canvas.width(); ++x) n += NearColour(canvas.At(x, y), c, tol);
  }
  return n;
}

TEST(Plots, TrajectoryShowsEveryLayerAndIsDeterministic) {
  const worlds::World world = SmallWorld();
  const RunFolder run = SampleRun();
  TrajectoryPlot plot;
  plot.title = "test";
  plot.world = &world;
  plot.truth = run.truth;
  plot.estimates = run.estimates;
  plot.gnss = run.gnss;
  plot.outages = OutageIntervals(run.report);
  plot.row_switches = {{"lio", run.report.runs[1].second.row_switches.events}};
  const Canvas a = RenderTrajectory(plot);
  EXPECT_EQ(a.width(), 1600);
  EXPECT_GT(a.height(), 300);
  EXPECT_GT(CountColour(a, ModeColor("glio")), 200);
  EXPECT_GT(CountColour(a, ModeColor("lio")), 200);
  EXPECT_GT(CountColour(a, GnssStateColor("float"), 20), 50);
  const Canvas b = RenderTrajectory(plot);
  EXPECT_EQ(a.rgba(), b.rgba());
  a.WritePng(std::string(GLIO_BINARY_DIR) + "/plots_test_trajectory.png");
}

TEST(Plots, ErrorsAndSweepRender) {
  const RunFolder run = SampleRun();
  ErrorsPlot ep;
  ep.title = "errors";
  ep.rows = run.errors;
  ep.outages = OutageIntervals(run.report);
  const Canvas e = RenderErrors(ep);
  EXPECT_GT(CountColour(e, ModeColor("lio")), 300);
  EXPECT_GT(CountColour(e, GnssStateColor("none"), 4), 1000);  // the state strip
  e.WritePng(std::string(GLIO_BINARY_DIR) + "/plots_test_errors.png");

  SweepPlot sp;
  sp.title = "sweep";
  for (double x : {0.0, 10.0, 20.0, 40.0, 60.0}) {
    for (int seed = 0; seed < 5; ++seed) {
      sp.points.push_back({"glio", x, 0.02 + 0.002 * x + 0.01 * seed, 0.5 + 0.02 * x, 0.03});
      std::optional<double> rec;
      if (x < 60) rec = 1.0 + 0.1 * x + 0.3 * seed;
      sp.points.push_back({"lio", x, 0.05 + 0.01 * x + 0.02 * seed, rec, 0.2});
    }
  }
  const Canvas s = RenderSweep(sp);
  EXPECT_GT(CountColour(s, ModeColor("glio")), 300);
  s.WritePng(std::string(GLIO_BINARY_DIR) + "/plots_test_sweep.png");
}

// A mode far off the others (gnss dead-reckoning an outage: metres against centimetres) is drawn
// off scale, so the others' errors stay readable: glio's line spans most of the translation
// panel's height instead of lying on its axis.
TEST(Plots, ErrorsPutAModeFarOffTheOthersOffScale) {
  ErrorsPlot ep;
  ep.title = "off scale";
  for (int i = 0; i <= 100; ++i) {
    const double t = 0.5 * i;
    ep.rows.push_back({"glio", t, 0.01 + 0.04 * std::sin(0.1 * t) * std::sin(0.1 * t), 0.1});
    ep.rows.push_back({"gnss", t, 0.04 * t * t, 0.2});
  }
  const Canvas e = RenderErrors(ep);
  // The translation panel lies between the legend (y 62) and the rotation panel (y 465 on).
  int top = e.height(), bottom = 0;
  const Color glio = ModeColor("glio");
  for (int y = 115; y < 390; ++y) {
    for (int x = 100; x < e.width() - 30; ++x) {
      if (NearColour(e.At(x, y), glio)) {
        top = std::min(top, y);
        bottom = std::max(bottom, y);
      }
    }
  }
  EXPECT_GT(bottom - top, 150) << "glio spans rows " << top << "-" << bottom;
  // gnss is still drawn, clamped at the top of the panel.
  EXPECT_GT(CountColour(e, ModeColor("gnss")), 300);
  e.WritePng(std::string(GLIO_BINARY_DIR) + "/plots_test_errors_off_scale.png");
}

// The same for sweep.png: gnss's max error through outages of 10-60 s (metres growing with the
// square of the outage) is clamped at the top of the max-error panel, and glio's median line
// spans the panel.
TEST(Plots, SweepPutsAModeFarOffTheOthersOffScale) {
  SweepPlot sp;
  sp.title = "sweep off scale";
  for (double x : {10.0, 20.0, 40.0, 60.0}) {
    for (int seed = 0; seed < 3; ++seed) {
      sp.points.push_back({"glio", x, 0.02 + 0.002 * x + 0.01 * seed, 1.0, 0.03});
      sp.points.push_back({"gnss", x, 0.03 * x * x, 1.0, 0.5});
    }
  }
  const Canvas s = RenderSweep(sp);
  // The max-error panel: x 100-825, y 120-720.
  int top = s.height(), bottom = 0;
  for (int y = 125; y < 715; ++y) {
    for (int x = 105; x < 820; ++x) {
      if (NearColour(s.At(x, y), ModeColor("glio"))) {
        top = std::min(top, y);
        bottom = std::max(bottom, y);
      }
    }
  }
  EXPECT_GT(bottom - top, 200) << "glio spans rows " << top << "-" << bottom;
  EXPECT_GT(CountColour(s, ModeColor("gnss")), 100);  // still drawn, at the top
  s.WritePng(std::string(GLIO_BINARY_DIR) + "/plots_test_sweep_off_scale.png");
}

TEST(RunFolderIo, WritesEveryFileAndRendersBack) {
  const worlds::World world = SmallWorld();
  const std::string dir = std::string(GLIO_BINARY_DIR) + "/plots_test_run";
  fs::remove_all(dir);
  RunFolder run = SampleRun();
  run.scenario_yaml = "name: plots_test\n";
  WriteRunFolder(dir, run, &world);
  for (const char* f :
       {"report.json", "gt.tum", "est_glio.tum", "est_lio.tum", "gnss.tum", "gnss_fixes.csv",
        "errors.csv", "trajectory.png", "errors.png", "index.html", "scenario.yaml"}) {
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  }
  std::ifstream in(dir + "/index.html");
  std::stringstream html;
  html << in.rdbuf();
  EXPECT_NE(html.str().find("src=\"trajectory.png\""), std::string::npos);
  EXPECT_EQ(html.str().find("http"), std::string::npos);   // no external assets
  EXPECT_NE(html.str().find("never"), std::string::npos);  // lio never recovered

  const RunFolder back = ReadRunFolder(dir);
  EXPECT_EQ(back.estimates.size(), 2u);
  EXPECT_EQ(back.errors.size(), run.errors.size());
  EXPECT_EQ(back.gnss.size(), run.gnss.size());
  // Redrawing from the files is deterministic and gives the same picture size.
  const Canvas before = ReadPng(dir + "/trajectory.png");
  RenderRunFolder(dir, &world);
  const Canvas once = ReadPng(dir + "/trajectory.png");
  RenderRunFolder(dir, &world);
  EXPECT_EQ(ReadPng(dir + "/trajectory.png").rgba(), once.rgba());
  EXPECT_EQ(once.width(), before.width());
  EXPECT_EQ(once.height(), before.height());
}

TEST(Html, EscapesAndSweepCsv) {
  EXPECT_EQ(HtmlEscape("<a & \"b\">"), "&lt;a &amp; &quot;b&quot;&gt;");
  SweepRow r;
  r.run_dir = "d0";
  r.values = {{"gnss.outages.0.duration_s", "60"}};
  r.mode = "glio";
  const std::string csv = FormatSweepCsv({r});
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "run_dir,gnss.outages.0.duration_s,seed,mode,headline,ate_anchored_trans_rmse_m,"
            "ate_anchored_rot_rmse_deg,align,ate_trans_rmse_m,ate_rot_rmse_deg,"
            "alignment_ill_conditioned,row_switches,max_outage_error_m,recovery_s,passed,"
            "ate_gnss_frame_trans_rmse_m");
  EXPECT_NE(csv.find("d0,60,0,glio,"), std::string::npos);
  // Recovery not scored (a mode without GNSS) is n/a, never "never" (an empty cell); the
  // rotation of an ill-conditioned alignment is left empty; the verdict is the mode's.
  r.recovery_scored = false;
  r.alignment_ill_conditioned = true;
  r.passed = false;
  const std::string lio = FormatSweepCsv({r});
  EXPECT_NE(lio.find(",0.000000,,1,0,0.000000,n/a,0,\n"), std::string::npos) << lio;
  // The GNSS-frame ATE where the mode has one.
  r.ate_gnss_frame_trans_rmse_m = 0.0625;
  EXPECT_NE(FormatSweepCsv({r}).find(",n/a,0,0.062500\n"), std::string::npos);
  // And in the page's last column (empty for a mode without one).
  SweepPage page;
  page.title = "sweep";
  page.rows = {r};
  EXPECT_NE(RenderSweepHtml(page).find("FAIL</td><td>0.062</td></tr>"), std::string::npos);
  page.rows.front().ate_gnss_frame_trans_rmse_m.reset();
  EXPECT_NE(RenderSweepHtml(page).find("FAIL</td><td></td></tr>"), std::string::npos);
}

}  // namespace
}  // namespace reports
