// Runs side by side: one table, one bar figure, one page.
#include "reports/compare.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

#include "reports/html.h"
#include "reports/plots.h"
#include "reports/plots_axes.h"
#include "reports/tum_io.h"

namespace reports {

namespace {

// Modes in order of first appearance over the runs.
std::vector<std::string> Modes(const std::vector<ComparedRun>& runs) {
  std::vector<std::string> modes;
  for (const ComparedRun& r : runs) {
    for (const auto& [mode, m] : r.report.runs) {
      if (std::find(modes.begin(), modes.end(), mode) == modes.end()) modes.push_back(mode);
    }
  }
  return modes;
}

// Shades of one hue per run: the runs of a mode stay recognisable as that mode.
Color RunShade(const std::string& mode, int mode_order, int run, int runs) {
  const Color base = ModeColor(mode, mode_order);
  return runs <= 1 ? base : base.Mix(palette::kBlack, 0.5 * run / (runs - 1.0));
}

}  // namespace

std::string FormatCompareCsv(const std::vector<ComparedRun>& runs) {
  std::string out =
      "run,scenario,seed,mode,headline,headline_ate_trans_rmse_m,ate_anchored_trans_rmse_m,"
      "align,ate_trans_rmse_m,rpe_trans_rmse_m,drift_pct_per_100m,row_switches,"
      "max_outage_error_m,passed,failure,ate_gnss_frame_trans_rmse_m\n";
  for (const ComparedRun& r : runs) {
    for (const auto& [mode, m] : r.report.runs) {
      out += fmt::format(
          "{},{},{},{},{},{:.6f},{:.6f},{},{:.6f},{:.6f},{:.6f},{},{:.6f},{},{},{}\n", r.label,
          r.report.scenario, r.report.seed, mode, m.headline, m.Headline().trans_m.rmse,
          m.ate_anchored.trans_m.rmse, m.align, m.ate.trans_m.rmse, m.rpe.trans_m.rmse,
          m.drift_pct_per_100m, m.row_switches.count, WorstOutageError(m), m.passed ? 1 : 0,
          m.failure.empty() ? "" : "failed",
          m.ate_gnss_frame ? fmt::format("{:.6f}", m.ate_gnss_frame->trans_m.rmse) : std::string());
    }
  }
  return out;
}

Canvas RenderCompare(const std::vector<ComparedRun>& runs, int width_px) {
  const std::vector<std::string> modes = Modes(runs);
  Canvas canvas(width_px, 900, palette::kWhite);
  canvas.DrawText(110, 18, fmt::format("{} runs compared", runs.size()), PlotTitleStyle());
  const int n = static_cast<int>(runs.size());
  for (int panel = 0; panel < 2; ++panel) {
    const auto value = [&](const ModeReport& m) {
      return panel == 0 ? m.Headline().trans_m.rmse : WorstOutageError(m);
    };
    double top = 0.0;
    for (const ComparedRun& r : runs) {
      for (const auto& [mode, m] : r.report.runs) top = std::max(top, value(m));
    }
    Axes ax;
    ax.left_px = 110.0;
    ax.right_px = width_px - 330.0;
    ax.top_px = 110.0 + panel * 390.0;
    ax.bottom_px = ax.top_px + 300.0;
    ax.x_min = 0.0;
    ax.x_max = static_cast<double>(std::max<std::size_t>(1, modes.size()));
    ax.y_min = 0.0;
    ax.y_max = top > 0.0 ? 1.1 * top : 1.0;
    ax.Draw(canvas, "", panel == 0 ? "headline ATE rmse [m]" : "worst outage error [m]");
    canvas.FillRect(ax.left_px - 30.0, ax.bottom_px + 2.0, ax.right_px + 30.0, ax.bottom_px + 28.0,
                    palette::kWhite);  // the modes are categories: no numeric x ticks
    for (std::size_t k = 0; k < modes.size(); ++k) {
      TextStyle label = PlotSmallStyle();
      label.align = TextAlign::kCentre;
      canvas.DrawText(ax.X(static_cast<double>(k) + 0.5), ax.bottom_px + 6, modes[k], label);
      for (int i = 0; i < n; ++i) {
        const ModeReport* m = runs[static_cast<std::size_t>(i)].report.Find(modes[k]);
        if (m == nullptr || !m->failure.empty()) continue;
        const double w = 0.8 / n;
        const double x0 = static_cast<double>(k) + 0.1 + i * w;
        canvas.FillRect(ax.X(x0), ax.Y(value(*m)), ax.X(x0 + 0.85 * w), ax.Y(0.0),
                        RunShade(modes[k], static_cast<int>(k), i, n));
      }
    }
  }
  std::vector<LegendEntry> legend;
  for (int i = 0; i < n; ++i) {
    legend.push_back({fmt::format("{}: {}", i + 1, runs[static_cast<std::size_t>(i)].label),
                      RunShade("glio", 0, i, n), LegendEntry::Kind::kBox});
  }
  DrawLegend(canvas, width_px - 20.0, 110.0, legend);
  return canvas;
}

std::string RenderCompareHtml(const std::vector<ComparedRun>& runs,
                              const std::vector<std::string>& links) {
  std::string h = HtmlHead("glio compare");
  h += "<h1>Runs compared</h1>\n<p><img src=\"compare.png\" alt=\"compare.png\"></p>\n";
  h += "<table>\n<tr><th>run</th><th>scenario</th><th>seed</th><th>mode</th>"
       "<th>headline ATE rmse [m]</th><th>anchored [m]</th><th>aligned [m] (alignment)</th>"
       "<th>RPE rmse</th><th>drift [%/100 m]</th><th>row switches</th>"
       "<th>worst outage error [m]</th><th>worst recovery [s]</th><th>checks</th>"
       "<th>GNSS frame [m]</th></tr>\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const ComparedRun& r = runs[i];
    for (const auto& [mode, m] : r.report.runs) {
      h += fmt::format("<tr><td><a href=\"{}\">{}</a></td><td>{}</td><td>{}</td><td>{}</td>",
                       HtmlEscape(links[i]), HtmlEscape(r.label), HtmlEscape(r.report.scenario),
                       r.report.seed, HtmlEscape(mode));
      if (!m.failure.empty()) {
        h += fmt::format("<td colspan=\"10\" class=\"fail\">FAILED: {}</td></tr>\n",
                         HtmlEscape(m.failure));
        continue;
      }
      h += fmt::format(
          "<td><b>{}</b> ({})</td><td>{}</td><td>{} ({})</td><td>{}</td><td>{}</td><td>{}</td>"
          "<td>{}</td><td>{}</td><td class=\"{}\">{}</td><td>{}</td></tr>\n",
          HtmlNumber(m.Headline().trans_m.rmse, 3), HtmlEscape(m.headline),
          HtmlNumber(m.ate_anchored.trans_m.rmse, 3), HtmlNumber(m.ate.trans_m.rmse, 3),
          HtmlEscape(m.align), HtmlNumber(m.rpe.trans_m.rmse, 3),
          HtmlNumber(m.drift_pct_per_100m, 3), m.row_switches.count,
          HtmlNumber(WorstOutageError(m), 3), WorstRecovery(m), m.passed ? "pass" : "fail",
          m.passed ? "pass" : "FAIL",
          m.ate_gnss_frame ? HtmlNumber(m.ate_gnss_frame->trans_m.rmse, 3) : std::string());
    }
  }
  return h + "</table>\n</body></html>\n";
}

void WriteCompare(const std::vector<ComparedRun>& runs,
                  const std::vector<std::string>& links,
                  const std::string& dir) {
  std::filesystem::create_directories(dir);
  WriteFileAtomic(dir + "/compare.csv", FormatCompareCsv(runs));
  RenderCompare(runs).WritePng(dir + "/compare.png");
  WriteFileAtomic(dir + "/index.html", RenderCompareHtml(runs, links));
}

}  // namespace reports
