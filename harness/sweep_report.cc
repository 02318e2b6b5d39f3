// Sweep summary: reads back each run's report.json (the runs are separate processes) and
// turns it into rows, a plot against the first varied key and a page.
#include "harness/sweep_report.h"

#include <cstdlib>
#include <filesystem>

#include "common/input_error.h"
#include "harness/sweep_manifest.h"
#include "metrics/metrics_stats.h"
#include "reports/html.h"
#include "reports/plots.h"
#include "reports/report_json.h"
#include "reports/tum_io.h"

namespace harness {

namespace fs = std::filesystem;

std::vector<reports::SweepGridRow> SweepGridRows(const std::vector<reports::SweepRow>& rows) {
  std::vector<reports::SweepGridRow> grid;
  std::vector<std::vector<const reports::SweepRow*>> members;
  for (const reports::SweepRow& r : rows) {
    std::size_t k = 0;
    while (k < grid.size() && !(grid[k].values == r.values && grid[k].mode == r.mode)) ++k;
    if (k == grid.size()) {
      grid.emplace_back();
      grid.back().values = r.values;
      grid.back().mode = r.mode;
      members.emplace_back();
    }
    members[k].push_back(&r);
  }
  for (std::size_t k = 0; k < grid.size(); ++k) {
    reports::SweepGridRow& g = grid[k];
    std::vector<double> ate, outage, recovery, gnss_frame;
    for (const reports::SweepRow* r : members[k]) {
      ++g.seeds;
      g.passed += r->passed ? 1 : 0;
      ate.push_back(r->headline == "anchored" ? r->ate_anchored_trans_rmse_m : r->ate_trans_rmse_m);
      outage.push_back(r->max_outage_error_m);
      g.recovery_scored = r->recovery_scored;
      if (r->recovery_scored && r->recovery_s) recovery.push_back(*r->recovery_s);
      if (r->ate_gnss_frame_trans_rmse_m) gnss_frame.push_back(*r->ate_gnss_frame_trans_rmse_m);
    }
    g.ate_median_m = metrics::Quantile(ate, 0.5);
    g.ate_p10_m = metrics::Quantile(ate, 0.1);
    g.ate_p90_m = metrics::Quantile(ate, 0.9);
    g.outage_median_m = metrics::Quantile(outage, 0.5);
    g.outage_p10_m = metrics::Quantile(outage, 0.1);
    g.outage_p90_m = metrics::Quantile(outage, 0.9);
    g.recovered = static_cast<int>(recovery.size());
    if (!recovery.empty()) g.recovery_median_s = metrics::Quantile(recovery, 0.5);
    if (!gnss_frame.empty()) g.ate_gnss_frame_median_m = metrics::Quantile(gnss_frame, 0.5);
  }
  return grid;
}

SweepSummary WriteSweepReport(const SweepPlan& plan,
                              const std::string& out_dir,
                              const std::string& title) {
  SweepSummary summary;
  std::vector<reports::SweepRow> rows;
  reports::SweepPlot plot;
  plot.title = "sweep " + title;
  if (!plan.axes.empty()) plot.x_label = plan.axes.front().key;
  for (const SweepRun& run : plan.runs) {
    const fs::path dir = fs::path("runs") / run.name;
    if (!RunIsComplete((fs::path(out_dir) / dir).string())) continue;
    const reports::RunReport report =
        reports::ReadRunReport((fs::path(out_dir) / dir / "report.json").string());
    for (const auto& [mode, r] : report.runs) {
      reports::SweepRow row;
      row.run_dir = dir.string();
      row.values = run.sets;
      row.seed = run.seed;
      row.mode = mode;
      row.headline = r.headline;
      row.ate_anchored_trans_rmse_m = r.ate_anchored.trans_m.rmse;
      row.ate_anchored_rot_rmse_deg = r.ate_anchored.rot_deg.rmse;
      row.align = r.align;
      row.ate_trans_rmse_m = r.ate.trans_m.rmse;
      row.ate_rot_rmse_deg = r.ate.rot_deg.rmse;
      row.alignment_ill_conditioned = r.alignment.ill_conditioned;
      row.row_switches = r.row_switches.count;
      for (const reports::OutageScore& o : r.gnss_outages) {
        row.max_outage_error_m = std::max(row.max_outage_error_m, o.max_error_m);
      }
      if (!r.gnss_outages.empty()) {
        row.recovery_s = r.gnss_outages.front().recovery_s;
        row.recovery_scored = r.gnss_outages.front().recovery_scored;
      }
      row.passed = r.passed;  // the mode's own verdict, not the run's
      if (r.ate_gnss_frame) row.ate_gnss_frame_trans_rmse_m = r.ate_gnss_frame->trans_m.rmse;
      if (!r.passed) summary.failed_modes.push_back(row.run_dir + " " + mode);
      rows.push_back(row);
      // The plot's x: the first axis' value when it is a number.
      if (!run.sets.empty()) {
        char* end = nullptr;
        const std::string& text = run.sets.front().second;
        const double x = std::strtod(text.c_str(), &end);
        if (end != text.c_str() && *end == '\0') {
          reports::SweepPoint p;
          p.mode = mode;
          p.x = x;
          p.max_error_m = row.max_outage_error_m;
          if (row.recovery_scored) p.recovery_s = row.recovery_s;
          p.recovery_scored = row.recovery_scored;
          p.ate_rmse_m = r.Headline().trans_m.rmse;
          plot.points.push_back(p);
        }
      }
    }
  }
  reports::WriteFileAtomic((fs::path(out_dir) / "sweep.csv").string(),
                           reports::FormatSweepCsv(rows));
  reports::SweepPage page;
  page.title = plot.title;
  page.rows = rows;
  page.grid = SweepGridRows(rows);
  if (!plot.points.empty()) {
    reports::WriteSweepPng(plot, (fs::path(out_dir) / "sweep.png").string());
    page.images.push_back("sweep.png");
  }
  reports::WriteFileAtomic((fs::path(out_dir) / "index.html").string(),
                           reports::RenderSweepHtml(page));
  summary.rows = static_cast<int>(rows.size());
  return summary;
}

CollectOutcome CollectSweep(const std::string& out_dir) {
  const StoredSweep stored = ReadSweepPlanFile(out_dir);
  CollectOutcome outcome;
  outcome.title = stored.title;
  outcome.total = static_cast<int>(stored.plan.runs.size());
  for (const SweepRun& run : stored.plan.runs) {
    const fs::path dir = fs::path(out_dir) / "runs" / run.name;
    if (!RunIsComplete(dir.string())) {
      outcome.missing.push_back(run.name);
      continue;
    }
    // A folder copied back under the wrong name must not be scored as this grid point.
    const std::string file = (dir / "report.json").string();
    const reports::RunReport report = reports::ReadRunReport(file);
    if (report.seed != run.seed) {
      throw glio::InputError(file + ": seed " + std::to_string(report.seed) +
                             ", but the sweep plans seed " + std::to_string(run.seed) +
                             " for this run");
    }
  }
  outcome.summary = WriteSweepReport(stored.plan, out_dir, stored.title);
  return outcome;
}

}  // namespace harness
