// Self-contained HTML pages for run and sweep folders.
#include "reports/html.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace reports {

namespace {

constexpr const char* kStyle = R"(<style>
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;margin:24px auto;
max-width:1640px;padding:0 16px;color:#1d1d1d;background:#fafaf7}
h1{font-size:26px;margin:0 0 4px}h2{font-size:19px;margin:28px 0 8px;border-bottom:1px solid #ddd}
.meta{color:#555;font-size:14px}.pass{color:#0a7d3b;font-weight:600}.fail{color:#c0143c;font-weight:600}
table{border-collapse:collapse;font-size:14px;background:#fff}
th,td{border:1px solid #d6d6d6;padding:5px 9px;text-align:right}
th{background:#eef1f4}td:first-child,th:first-child{text-align:left}
img{max-width:100%;border:1px solid #ddd;background:#fff;margin:6px 0}
pre{background:#fff;border:1px solid #ddd;padding:10px;font-size:12px;overflow:auto;max-height:480px}
.files a{margin-right:14px}
</style>)";

std::string Opt(const std::optional<double>& v, int decimals, const char* none) {
  return v ? HtmlNumber(*v, decimals) : std::string(none);
}

// "n/a" where recovery is not scored, "never" where it did not happen.
std::string Recovery(const std::optional<double>& v, bool scored) {
  return scored ? Opt(v, 2, "never") : std::string("n/a");
}

// The headline figure in bold.
std::string Headline(const std::string& text, bool headline) {
  return headline ? "<b>" + text + "</b>" : text;
}

// Summary table, one row per mode: anchored and aligned ATE side by side, the headline in bold,
// an ill-conditioned alignment's rotation replaced by its warning.
std::string RunSummaryTable(const RunReport& r) {
  std::string h =
      "<h2>Summary</h2>\n<table>\n<tr><th>mode</th><th>ATE anchored rmse [m]</th>"
      "<th>ATE aligned rmse [m]</th><th>alignment</th><th>ATE max [m] (headline)</th>"
      "<th>rot anchored rmse [&deg;]</th><th>rot aligned rmse [&deg;]</th><th>RPE rmse</th>"
      "<th>RPE rot rmse [&deg;]</th><th>KITTI t [%]</th><th>KITTI r [&deg;/100 m]</th>"
      "<th>drift [%/100 m]</th><th>row switches</th><th>row correct</th>"
      "<th>lateral rmse [m]</th><th>outages</th><th>worst recovery [s]</th>"
      "<th>scan median / p95 [ms]</th><th>real-time factor</th><th>local map max [MB]</th>"
      "<th>keyframes (MB)</th><th>checks</th></tr>\n";
  std::string warnings;
  for (const auto& [mode, m] : r.runs) {
    if (!m.failure.empty()) {
      h += fmt::format("<tr><td>{}</td><td colspan=\"21\" class=\"fail\">FAILED: {}</td></tr>\n",
                       HtmlEscape(mode), HtmlEscape(m.failure));
      continue;
    }
    const bool anchored = m.headline == "anchored";
    const std::string rot_aligned = m.alignment.ill_conditioned
                                        ? std::string("<span class=\"fail\">ill-conditioned</span>")
                                        : Headline(HtmlNumber(m.ate.rot_deg.rmse, 3), !anchored);
    if (m.alignment.ill_conditioned) {
      warnings += fmt::format("<p class=\"fail\">warning: {}: {}</p>\n", HtmlEscape(mode),
                              HtmlEscape(m.alignment.warning));
    }
    h += fmt::format(
        "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
        "<td>{} (per {} {})</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
        "<td>{} ({} at headlands)</td><td>{:.1f} %</td><td>{}</td><td>{}</td><td>{}</td>"
        "<td>{} / {}</td><td>{}</td><td>{}</td><td>{} ({})</td><td class=\"{}\">{}</td></tr>\n",
        HtmlEscape(mode), Headline(HtmlNumber(m.ate_anchored.trans_m.rmse, 3), anchored),
        Headline(HtmlNumber(m.ate.trans_m.rmse, 3), !anchored), HtmlEscape(m.align),
        HtmlNumber(m.Headline().trans_m.max, 3),
        Headline(HtmlNumber(m.ate_anchored.rot_deg.rmse, 3), anchored), rot_aligned,
        HtmlNumber(m.rpe.trans_m.rmse, 3), HtmlNumber(m.rpe.delta, 1), HtmlEscape(m.rpe.unit),
        HtmlNumber(m.rpe.rot_deg.rmse, 3), Opt(m.kitti.t_err_pct, 3, "&ndash;"),
        Opt(m.kitti.r_err_deg_per_100m, 3, "&ndash;"), HtmlNumber(m.drift_pct_per_100m, 3),
        m.row_switches.count, m.row_switches.headland_count,
        100.0 * m.row_switches.row_correct_fraction,
        HtmlNumber(m.row_switches.lateral_err_m.rmse, 3), m.gnss_outages.size(), WorstRecovery(m),
        HtmlNumber(m.timing.scan_ms_median, 1), HtmlNumber(m.timing.scan_ms_p95, 1),
        HtmlNumber(m.timing.realtime_factor, 2), HtmlNumber(m.memory.local_map_mb_max, 1),
        m.memory.keyframes, HtmlNumber(m.memory.keyframe_map_mb, 1), m.passed ? "pass" : "fail",
        m.passed ? "pass" : "FAIL");
  }
  h += "</table>\n<p class=\"meta\">bold: the headline figure (anchored ATE for modes that "
       "use GNSS, aligned for the others). Anchored: no alignment, the estimate starts on the "
       "truth.</p>\n";
  // Where the robot would have said it was on the Earth (replay/gnss_frame.h).
  std::string gnss_frame;
  for (const auto& [mode, m] : r.runs) {
    if (!m.ate_gnss_frame) continue;
    gnss_frame += fmt::format("{}{} {} m / {} deg", gnss_frame.empty() ? "" : ", ",
                              HtmlEscape(mode), HtmlNumber(m.ate_gnss_frame->trans_m.rmse, 3),
                              HtmlNumber(m.ate_gnss_frame->rot_deg.rmse, 3));
  }
  if (!gnss_frame.empty()) {
    h += "<p class=\"meta\">ATE in the GNSS frame (each core's own T_W_G at each scan, no "
         "anchor, no alignment): " +
         gnss_frame + ".</p>\n";
  }
  return h + warnings;
}

// Per grid point and mode: median [10 %, 90 %] over the seeds.
std::string SweepGridTable(const std::vector<SweepGridRow>& grid) {
  if (grid.empty()) return "";
  std::string h = "<h2>Grid points</h2>\n<table>\n<tr>";
  for (const auto& [key, value] : grid.front().values) h += "<th>" + HtmlEscape(key) + "</th>";
  h += "<th>mode</th><th>seeds</th><th>headline ATE [m]: median [10 %, 90 %]</th>"
       "<th>max outage error [m]: median [10 %, 90 %]</th><th>recovery [s]: median "
       "(recovered)</th><th>checks passed</th><th>ATE GNSS frame [m]: median</th></tr>\n";
  for (const SweepGridRow& g : grid) {
    h += "<tr>";
    for (const auto& [key, value] : g.values) h += "<td>" + HtmlEscape(value) + "</td>";
    const std::string recovery =
        !g.recovery_scored ? std::string("n/a")
                           : fmt::format("{} ({} of {})", Opt(g.recovery_median_s, 2, "never"),
                                         g.recovered, g.seeds);
    h += fmt::format(
        "<td>{}</td><td>{}</td><td>{} [{}, {}]</td><td>{} [{}, {}]</td><td>{}</td>"
        "<td class=\"{}\">{} of {}</td><td>{}</td></tr>\n",
        HtmlEscape(g.mode), g.seeds, HtmlNumber(g.ate_median_m, 3), HtmlNumber(g.ate_p10_m, 3),
        HtmlNumber(g.ate_p90_m, 3), HtmlNumber(g.outage_median_m, 3), HtmlNumber(g.outage_p10_m, 3),
        HtmlNumber(g.outage_p90_m, 3), recovery, g.passed == g.seeds ? "pass" : "fail", g.passed,
        g.seeds, Opt(g.ate_gnss_frame_median_m, 3, ""));
  }
  return h + "</table>\n";
}

}  // namespace

std::string HtmlNumber(double v, int decimals) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, decimals) : std::string("&ndash;");
}

std::string HtmlHead(const std::string& title) {
  return fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
      "<title>{}</title>\n{}\n</head><body>\n",
      HtmlEscape(title), kStyle);
}

std::string WorstRecovery(const ModeReport& m) {
  std::string worst = "&ndash;";
  double worst_s = 0.0;
  for (const OutageScore& o : m.gnss_outages) {
    if (!o.recovery_scored) {
      if (worst == "&ndash;") worst = "n/a";
      continue;
    }
    if (!o.recovery_s) return "never";
    worst_s = std::max(worst_s, *o.recovery_s);
    worst = HtmlNumber(worst_s, 2);
  }
  return worst;
}

double WorstOutageError(const ModeReport& m) {
  double worst = 0.0;
  for (const OutageScore& o : m.gnss_outages) worst = std::max(worst, o.max_error_m);
  return worst;
}

std::string HtmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string RenderRunHtml(const RunPage& page) {
  const RunReport& r = page.report;
  std::string h = HtmlHead(fmt::format("glio run: {}", r.scenario));
  h += fmt::format(
      "<h1>Run: {}</h1>\n<p class=\"meta\">seed {} &middot; git {} &middot; {} "
      "&middot; checks: <span class=\"{}\">{}</span></p>\n",
      HtmlEscape(r.scenario), r.seed, HtmlEscape(r.git), HtmlEscape(r.schema),
      r.passed ? "pass" : "fail", r.passed ? "passed" : "FAILED");

  h += RunSummaryTable(r);

  // Figures.
  h += "<h2>Figures</h2>\n";
  for (const std::string& img : page.images) {
    h += fmt::format("<p><img src=\"{0}\" alt=\"{0}\"></p>\n", HtmlEscape(img));
  }

  // Outages and row-switch events per mode.
  h += "<h2>GNSS outages</h2>\n<table>\n<tr><th>mode</th><th>cause</th><th>start [s]</th>"
       "<th>duration [s]</th><th>max error [m]</th><th>error at end [m]</th>"
       "<th>GNSS back as</th><th>threshold [m]</th><th>recovery [s]</th></tr>\n";
  for (const auto& [mode, m] : r.runs) {
    for (const OutageScore& o : m.gnss_outages) {
      h += fmt::format(
          "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
          "<td>{}</td><td class=\"{}\">{}</td></tr>\n",
          HtmlEscape(mode), HtmlEscape(o.cause), HtmlNumber(o.start_s, 1),
          HtmlNumber(o.duration_s, 1), HtmlNumber(o.max_error_m, 3),
          HtmlNumber(o.error_at_end_m, 3), HtmlEscape(o.return_status),
          HtmlNumber(o.recovery_threshold_m, 3), o.recovery_s || !o.recovery_scored ? "" : "fail",
          Recovery(o.recovery_s, o.recovery_scored));
    }
  }
  h += "</table>\n<h2>Row switches</h2>\n<table>\n<tr><th>mode</th><th>start [s]</th>"
       "<th>end [s]</th><th>true lane</th><th>estimated lane</th><th>at headland</th></tr>\n";
  for (const auto& [mode, m] : r.runs) {
    for (const RowSwitchEvent& e : m.row_switches.events) {
      h += fmt::format(
          "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
          "</tr>\n",
          HtmlEscape(mode), HtmlNumber(e.t_start_s, 2), HtmlNumber(e.t_end_s, 2), e.true_row,
          e.est_row, e.at_headland ? "yes" : "no");
    }
  }
  h += "</table>\n";

  if (!page.files.empty()) {
    h += "<h2>Files</h2>\n<p class=\"files\">";
    for (const std::string& f : page.files) {
      h += fmt::format("<a href=\"{0}\">{0}</a>", HtmlEscape(f));
    }
    h += "</p>\n";
  }
  if (!page.scenario_yaml.empty()) {
    h += "<h2>Scenario</h2>\n<pre>" + HtmlEscape(page.scenario_yaml) + "</pre>\n";
  }
  h += "</body></html>\n";
  return h;
}

std::string FormatSweepCsv(const std::vector<SweepRow>& rows) {
  std::string out = "run_dir";
  if (!rows.empty()) {
    for (const auto& [key, value] : rows.front().values) out += "," + key;
  }
  out +=
      ",seed,mode,headline,ate_anchored_trans_rmse_m,ate_anchored_rot_rmse_deg,align,"
      "ate_trans_rmse_m,ate_rot_rmse_deg,alignment_ill_conditioned,row_switches,"
      "max_outage_error_m,recovery_s,passed,ate_gnss_frame_trans_rmse_m\n";
  for (const SweepRow& r : rows) {
    out += r.run_dir;
    for (const auto& [key, value] : r.values) out += "," + value;
    // recovery_s: empty when never recovered, "n/a" when not scored; the aligned rotation of
    // an ill-conditioned alignment is left empty.
    out += fmt::format(
        ",{},{},{},{:.6f},{:.6f},{},{:.6f},{},{},{},{:.6f},{},{},{}\n", r.seed, r.mode, r.headline,
        r.ate_anchored_trans_rmse_m, r.ate_anchored_rot_rmse_deg, r.align, r.ate_trans_rmse_m,
        r.alignment_ill_conditioned ? std::string() : fmt::format("{:.6f}", r.ate_rot_rmse_deg),
        r.alignment_ill_conditioned ? 1 : 0, r.row_switches, r.max_outage_error_m,
        !r.recovery_scored ? std::string("n/a")
        : r.recovery_s     ? fmt::format("{:.3f}", *r.recovery_s)
                           : std::string(),
        r.passed ? 1 : 0,
        r.ate_gnss_frame_trans_rmse_m ? fmt::format("{:.6f}", *r.ate_gnss_frame_trans_rmse_m)
                                      : std::string());
  }
  return out;
}

std::string RenderSweepHtml(const SweepPage& page) {
  std::string h = HtmlHead(page.title);
  h += fmt::format("<h1>{}</h1>\n<p class=\"meta\">{} run(s) &times; mode</p>\n",
                   HtmlEscape(page.title), page.rows.size());
  h += "<h2>Figures</h2>\n";
  for (const std::string& img : page.images) {
    h += fmt::format("<p><img src=\"{0}\" alt=\"{0}\"></p>\n", HtmlEscape(img));
  }
  h += SweepGridTable(page.grid);
  h += "<h2>Runs</h2>\n<table>\n<tr><th>run</th>";
  if (!page.rows.empty()) {
    for (const auto& [key, value] : page.rows.front().values) {
      h += "<th>" + HtmlEscape(key) + "</th>";
    }
  }
  h += "<th>seed</th><th>mode</th><th>ATE anchored rmse [m]</th><th>ATE aligned rmse [m]</th>"
       "<th>alignment</th><th>rot anchored rmse [&deg;]</th><th>rot aligned rmse [&deg;]</th>"
       "<th>row switches</th><th>max outage error [m]</th><th>recovery [s]</th>"
       "<th>checks</th><th>ATE GNSS frame rmse [m]</th></tr>\n";
  for (const SweepRow& r : page.rows) {
    h += fmt::format("<tr><td><a href=\"{0}/index.html\">{0}</a></td>", HtmlEscape(r.run_dir));
    for (const auto& [key, value] : r.values) h += "<td>" + HtmlEscape(value) + "</td>";
    h += fmt::format(
        "<td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
        "<td>{}</td><td>{}</td><td class=\"{}\">{}</td><td>{}</td></tr>\n",
        r.seed, HtmlEscape(r.mode),
        Headline(HtmlNumber(r.ate_anchored_trans_rmse_m, 3), r.headline == "anchored"),
        Headline(HtmlNumber(r.ate_trans_rmse_m, 3), r.headline != "anchored"), HtmlEscape(r.align),
        HtmlNumber(r.ate_anchored_rot_rmse_deg, 3),
        r.alignment_ill_conditioned ? std::string("ill-conditioned")
                                    : HtmlNumber(r.ate_rot_rmse_deg, 3),
        r.row_switches, HtmlNumber(r.max_outage_error_m, 3),
        Recovery(r.recovery_s, r.recovery_scored), r.passed ? "pass" : "fail",
        r.passed ? "pass" : "FAIL", Opt(r.ate_gnss_frame_trans_rmse_m, 3, ""));
  }
  h += "</table>\n</body></html>\n";
  return h;
}

}  // namespace reports
