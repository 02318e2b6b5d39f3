// The table `glio run` and `glio replay` print: anchored and aligned ATE side by side, the
// headline marked, the rotation of an ill-conditioned alignment replaced by a warning.
#include <fmt/format.h>

#include <algorithm>

#include "harness/run.h"

namespace harness {

namespace {

// Worst outage error and recovery of a mode: "-" without outages, "n/a" where recovery is not
// scored (no GNSS in the mode, or only 0 s outages), "never" when one did not recover.
std::pair<std::string, std::string> OutageCells(const reports::ModeReport& r) {
  if (r.gnss_outages.empty()) return {"-", "-"};
  double outage_max = 0.0;
  double recovery = 0.0;
  bool never = false;
  bool scored = false;
  for (const reports::OutageScore& o : r.gnss_outages) {
    outage_max = std::max(outage_max, o.max_error_m);
    if (!o.recovery_scored) continue;
    scored = true;
    if (o.recovery_s) {
      recovery = std::max(recovery, *o.recovery_s);
    } else {
      never = true;
    }
  }
  const std::string rec = !scored ? "n/a" : never ? "never" : fmt::format("{:.2f}", recovery);
  return {fmt::format("{:.3f}", outage_max), rec};
}

// "0.0123*": the headline figure carries a star.
std::string Cell(double v, int precision, bool headline) {
  return fmt::format("{:.{}f}{}", v, precision, headline ? "*" : "");
}

}  // namespace

std::string FormatSummaryTable(const reports::RunReport& report) {
  std::string out = fmt::format(
      "{:<8} {:>11} {:>11} {:>7} {:>10} {:>10} {:>9} {:>8} {:>5} {:>9} {:>7} {:>8} {:>6}\n", "mode",
      "ATE anch m", "ATE alig m", "align", "anch deg", "alig deg", "RPE m/1m", "drift %", "rows",
      "outage m", "recov s", "scan ms", "checks");
  std::string warnings;
  for (const auto& [mode, r] : report.runs) {
    if (!r.failure.empty()) {
      out += fmt::format("{:<8} FAILED: {}\n", mode, r.failure);
      continue;
    }
    const bool anchored = r.headline == "anchored";
    const auto [outage, recovery] = OutageCells(r);
    const std::string aligned_rot = r.alignment.ill_conditioned
                                        ? std::string("ill-cond")
                                        : Cell(r.ate.rot_deg.rmse, 3, !anchored);
    out += fmt::format(
        "{:<8} {:>11} {:>11} {:>7} {:>10} {:>10} {:>9.4f} {:>8.3f} {:>5} {:>9} {:>7} {:>8.2f} "
        "{:>6}\n",
        mode, Cell(r.ate_anchored.trans_m.rmse, 4, anchored),
        Cell(r.ate.trans_m.rmse, 4, !anchored), r.align,
        Cell(r.ate_anchored.rot_deg.rmse, 3, anchored), aligned_rot, r.rpe.trans_m.rmse,
        r.drift_pct_per_100m, r.row_switches.count, outage, recovery, r.timing.scan_ms_median,
        r.passed ? "pass" : "FAIL");
    if (r.alignment.ill_conditioned)
      warnings += fmt::format("warning: {}: {}\n", mode, r.alignment.warning);
  }
  out += "(* headline: anchored ATE for modes that use GNSS, aligned for the others)\n";
  // Where the robot would have said it was on the Earth: the core's own T_W_G, no anchor.
  std::string gnss_frame;
  for (const auto& [mode, r] : report.runs) {
    if (!r.ate_gnss_frame) continue;
    gnss_frame += fmt::format("{}{} {:.4f} m / {:.3f} deg", gnss_frame.empty() ? "" : ", ", mode,
                              r.ate_gnss_frame->trans_m.rmse, r.ate_gnss_frame->rot_deg.rmse);
  }
  if (!gnss_frame.empty()) {
    out +=
        "in the GNSS frame (each core's own T_W_G, no anchor, no alignment): " + gnss_frame + "\n";
  }
  return out + warnings;
}

}  // namespace harness
