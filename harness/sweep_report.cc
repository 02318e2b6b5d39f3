// Sweep summary: reads back each run's report.json (the runs are separate processes) and
// turns it into rows, a plot against the first varied key and a page.
#include "harness/sweep_report.h"

#include <cstdlib>
#include <filesystem>

#include "harness/scenario_error.h"
#include "harness/sweep_manifest.h"
#include "reports/html.h"
#include "reports/plots.h"
#include "reports/report_json.h"
#include "reports/tum_io.h"

namespace harness {

namespace fs = std::filesystem;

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
      throw InputError(file + ": seed " + std::to_string(report.seed) +
                       ", but the sweep plans seed " + std::to_string(run.seed) + " for this run");
    }
  }
  outcome.summary = WriteSweepReport(stored.plan, out_dir, stored.title);
  return outcome;
}

}  // namespace harness
