// Tests reports/compare: the table has a row per run and mode with the headline figure, failed
// modes are marked, the figure draws a bar per run in the mode's colour, the page links runs.
#include "reports/compare.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "reports/plots.h"

namespace reports {
namespace {

std::vector<ComparedRun> TwoRuns() {
  std::vector<ComparedRun> runs(2);
  for (int i = 0; i < 2; ++i) {
    runs[i].label = "run" + std::to_string(i);
    runs[i].report.scenario = "quick";
    ModeReport glio;
    glio.headline = "anchored";
    glio.ate_anchored.trans_m.rmse = 0.1 * (i + 1);
    glio.ate.trans_m.rmse = 0.05;
    OutageScore o;
    o.max_error_m = 0.3;
    glio.gnss_outages.push_back(o);
    runs[i].report.runs.emplace_back("glio", glio);
  }
  ModeReport broken;
  broken.failure = "exited with code 3";
  broken.passed = false;
  runs[1].report.runs.emplace_back("mine", broken);
  return runs;
}

TEST(Compare, CsvRowsCarryTheHeadlineAndFailures) {
  const std::string csv = FormatCompareCsv(TwoRuns());
  EXPECT_NE(csv.find("run0,quick,0,glio,anchored,0.100000,0.100000,se3,0.050000,"),
            std::string::npos)
      << csv;
  EXPECT_NE(csv.find("run1,quick,0,glio,anchored,0.200000,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("run1,quick,0,mine,aligned,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",0,failed,\n"), std::string::npos) << csv;
  // The GNSS-frame ATE where the mode has one, last.
  std::vector<ComparedRun> runs = TwoRuns();
  runs[0].report.runs[0].second.ate_gnss_frame = AteBlock{};
  runs[0].report.runs[0].second.ate_gnss_frame->trans_m.rmse = 0.0625;
  EXPECT_NE(FormatCompareCsv(runs).find(",1,,0.062500\n"), std::string::npos);
  // And in the page's last column, empty for a mode without one.
  const std::string page = RenderCompareHtml(runs, {"a", "b"});
  EXPECT_NE(page.find("pass</td><td>0.062</td></tr>"), std::string::npos) << page;
  EXPECT_EQ(RenderCompareHtml(TwoRuns(), {"a", "b"}).find("<td>0.062</td>"), std::string::npos);
}

TEST(Compare, FigureAndPage) {
  const Canvas c = RenderCompare(TwoRuns());
  const Color glio = ModeColor("glio", 0);
  int n = 0;
  for (int y = 0; y < c.height(); ++y) {
    for (int x = 0; x < c.width(); ++x) n += c.At(x, y) == glio ? 1 : 0;
  }
  EXPECT_GT(n, 1000);  // the first run's bars are drawn in glio's own colour
  const std::string page = RenderCompareHtml(TwoRuns(), {"../a/index.html", "../b/index.html"});
  EXPECT_NE(page.find("href=\"../b/index.html\""), std::string::npos);
  EXPECT_NE(page.find("FAILED: exited with code 3"), std::string::npos);
  const std::string dir = (std::filesystem::temp_directory_path() / "glio_compare_test").string();
  WriteCompare(TwoRuns(), {"a", "b"}, dir);
  for (const char* f : {"compare.csv", "compare.png", "index.html"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  }
}

}  // namespace
}  // namespace reports
