// Tests harness/sweep_report SweepGridRows: per grid point and mode, the median and 10-90 % of
// the headline ATE over the seeds (hand-computed), recovery only where scored, seeds passed, the
// GNSS-frame ATE where a mode has one.
#include <gtest/gtest.h>

#include "harness/sweep_report.h"
#include "reports/html.h"

namespace harness {
namespace {

reports::SweepRow Row(const std::string& value, const std::string& mode, double ate, bool pass) {
  reports::SweepRow r;
  r.values = {{"gnss.outages.0.duration_s", value}};
  r.mode = mode;
  r.headline = mode == "glio" ? "anchored" : "aligned";
  r.ate_anchored_trans_rmse_m = mode == "glio" ? ate : 9.0;
  r.ate_trans_rmse_m = mode == "glio" ? 9.0 : ate;
  r.max_outage_error_m = 2.0 * ate;
  r.recovery_scored = mode == "glio";
  if (r.recovery_scored && ate < 0.45) r.recovery_s = 10.0 * ate;
  r.passed = pass;
  if (mode == "glio") r.ate_gnss_frame_trans_rmse_m = 2.0 * ate;
  return r;
}

TEST(SweepGrid, MedianAndPercentilesPerGridPointAndMode) {
  // 5 seeds of glio at 10 s: ATE 0.1 .. 0.5; numpy's percentiles: p10 0.14, p50 0.3, p90 0.46.
  std::vector<reports::SweepRow> rows;
  for (int s = 1; s <= 5; ++s) rows.push_back(Row("10", "glio", 0.1 * s, s != 5));
  rows.push_back(Row("10", "lio", 0.7, true));
  rows.push_back(Row("20", "glio", 0.2, true));
  const std::vector<reports::SweepGridRow> grid = SweepGridRows(rows);
  ASSERT_EQ(grid.size(), 3u);
  const reports::SweepGridRow& g = grid[0];
  EXPECT_EQ(g.mode, "glio");
  EXPECT_EQ(g.seeds, 5);
  EXPECT_EQ(g.passed, 4);
  EXPECT_NEAR(g.ate_median_m, 0.3, 1e-12);
  EXPECT_NEAR(g.ate_p10_m, 0.14, 1e-12);
  EXPECT_NEAR(g.ate_p90_m, 0.46, 1e-12);
  EXPECT_NEAR(g.outage_median_m, 0.6, 1e-12);
  EXPECT_EQ(g.recovered, 4);  // the 0.5 m seed never recovered
  ASSERT_TRUE(g.recovery_median_s.has_value());
  EXPECT_NEAR(*g.recovery_median_s, 2.5, 1e-12);
  ASSERT_TRUE(g.ate_gnss_frame_median_m.has_value());
  EXPECT_NEAR(*g.ate_gnss_frame_median_m, 0.6, 1e-12);
  EXPECT_EQ(grid[1].mode, "lio");
  EXPECT_NEAR(grid[1].ate_median_m, 0.7, 1e-12);  // lio's headline is the aligned ATE
  EXPECT_FALSE(grid[1].recovery_scored);
  EXPECT_FALSE(grid[1].ate_gnss_frame_median_m.has_value());  // lio has no GNSS frame
  // The page's grid table: the median in its last column, empty for lio.
  reports::SweepPage page;
  page.grid = grid;
  const std::string html = reports::RenderSweepHtml(page);
  EXPECT_NE(html.find("4 of 5</td><td>0.600</td></tr>"), std::string::npos) << html;
  EXPECT_NE(html.find("1 of 1</td><td></td></tr>"), std::string::npos) << html;
  EXPECT_EQ(grid[2].values[0].second, "20");
}

}  // namespace
}  // namespace harness
