// Effect ablation: the plan, the per-variant summary and its table and picture.
#include "harness/realism_ablation.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "harness/realism.h"
#include "harness/realism_stats.h"
#include "reports/plots.h"
#include "reports/raster.h"
#include "reports/report_json.h"
#include "reports/tum_io.h"

namespace harness {
namespace fs = std::filesystem;

namespace {

std::pair<std::string, std::string> SplitSet(const std::string& set) {
  const std::size_t eq = set.find('=');
  return {set.substr(0, eq), set.substr(eq + 1)};
}

std::string VariantOf(const std::string& run_name) {
  return run_name.substr(0, run_name.rfind("_seed"));
}

}  // namespace

SweepPlan BuildAblationPlan(const std::string& scenario_path,
                            const std::vector<std::string>& sets,
                            int num_seeds,
                            std::uint64_t base_seed) {
  SweepPlan plan;
  plan.scenario_path = scenario_path;
  plan.base_sets = sets;
  for (int k = 0; k < num_seeds; ++k)
    plan.seeds.push_back(base_seed + static_cast<std::uint64_t>(k));
  std::vector<std::pair<std::string, std::vector<std::string>>> variants;
  variants.emplace_back("all_on", std::vector<std::string>{});
  std::vector<std::string> all;
  for (const RealismEffect& e : RealismEffects()) {
    variants.emplace_back("no_" + e.name, e.off_sets);
    all.insert(all.end(), e.off_sets.begin(), e.off_sets.end());
  }
  variants.emplace_back("all_off", all);
  for (const auto& [name, off] : variants) {
    for (std::uint64_t seed : plan.seeds) {
      SweepRun run;
      run.name = name + "_seed" + std::to_string(seed);
      run.seed = seed;
      for (const std::string& s : off) run.sets.push_back(SplitSet(s));
      plan.runs.push_back(run);
    }
  }
  return plan;
}

namespace {

void WritePicture(const std::vector<AblationRow>& rows,
                  const std::vector<std::string>& variants,
                  const std::vector<std::string>& modes,
                  const std::string& title,
                  const std::string& path) {
  const int bar_w = 22, group_gap = 26;
  const int group_w = static_cast<int>(modes.size()) * bar_w + group_gap;
  const int width = std::max(1200, 160 + group_w * static_cast<int>(variants.size()));
  reports::Canvas c(width, 760);
  reports::TextStyle t;
  t.scale = 3.0;
  c.DrawText(40, 20,
             "Effect ablation: " + title + " (ATE RMSE per mode, mean over seeds; log scale)", t);
  // A log axis by decades: one mode that fails (metres) and one that holds (millimetres) are
  // both readable in one picture (field, seed 1: 0.005 to 12.8 m).
  double lo = 0.0, hi = 0.0;
  for (const AblationRow& r : rows) {
    if (!(r.ate_trans_rmse_m > 0.0) || !std::isfinite(r.ate_trans_rmse_m)) continue;
    lo = lo > 0.0 ? std::min(lo, r.ate_trans_rmse_m) : r.ate_trans_rmse_m;
    hi = std::max(hi, r.ate_trans_rmse_m);
  }
  const int dec_lo = lo > 0.0 ? static_cast<int>(std::floor(std::log10(lo))) : -3;
  const int dec_hi =
      std::max(dec_lo + 1, hi > 0.0 ? static_cast<int>(std::ceil(std::log10(hi))) : 0);
  const double x0 = 110, y0 = 110, y1 = 600;
  const auto y_of = [&](double v) {
    const double d = v > 0.0 && std::isfinite(v) ? std::log10(v) : dec_lo;
    const double f = std::clamp((d - dec_lo) / (dec_hi - dec_lo), 0.0, 1.0);
    return y1 - (y1 - y0) * f;
  };
  c.StrokeRect(x0, y0, width - 40, y1, reports::palette::kGrey, 1.5);
  reports::TextStyle s;
  s.scale = 1.7;
  s.color = reports::palette::kGrey;
  for (int k = dec_lo; k <= dec_hi; ++k) {
    const double v = std::pow(10.0, k);
    const double y = y_of(v);
    c.DrawLine({x0, y}, {x0 - 8, y}, reports::palette::kGrey, 1.5);
    if (k > dec_lo && k < dec_hi)
      c.DrawLine({x0, y}, {width - 40.0, y}, reports::palette::kLightGrey, 1.0);
    c.DrawText(8, y - 8, FormatNumber(v, std::max(0, -k)) + " m", s);
  }
  for (std::size_t vi = 0; vi < variants.size(); ++vi) {
    const double gx = x0 + 20 + static_cast<double>(vi * group_w);
    for (std::size_t mi = 0; mi < modes.size(); ++mi) {
      for (const AblationRow& r : rows) {
        if (r.variant != variants[vi] || r.mode != modes[mi]) continue;
        const double h = y1 - y_of(r.ate_trans_rmse_m);
        const reports::Color col = reports::ModeColor(r.mode, static_cast<int>(mi));
        c.FillRect(gx + static_cast<double>(mi * bar_w), y1 - h,
                   gx + static_cast<double>((mi + 1) * bar_w) - 3, y1, col);
        if (r.row_switches > 0.0) {
          reports::TextStyle w;
          w.scale = 1.5;
          w.color = reports::palette::kVermillion;
          c.DrawText(gx + static_cast<double>(mi * bar_w), y1 - h - 18, "R", w);
        }
      }
    }
    reports::TextStyle l;
    l.scale = 1.6;
    c.DrawText(gx, y1 + 12 + static_cast<double>(18 * (vi % 2)), variants[vi], l);
  }
  for (std::size_t mi = 0; mi < modes.size(); ++mi) {
    reports::TextStyle m;
    m.scale = 2.0;
    m.color = reports::ModeColor(modes[mi], static_cast<int>(mi));
    c.DrawText(x0 + 20 + 120.0 * static_cast<double>(mi), 680, modes[mi], m);
  }
  reports::TextStyle note;
  note.scale = 1.7;
  note.color = reports::palette::kVermillion;
  c.DrawText(x0 + 40 + 120.0 * static_cast<double>(modes.size()), 680, "R: row switches (mean > 0)",
             note);
  c.WritePng(path);
}

}  // namespace

std::vector<AblationRow> WriteAblationReport(const SweepPlan& plan,
                                             const std::string& out_dir,
                                             const std::string& title) {
  std::map<std::pair<std::string, std::string>, AblationRow> by_key;
  std::vector<std::string> variants, modes;
  for (const SweepRun& run : plan.runs) {
    const std::string variant = VariantOf(run.name);
    if (std::find(variants.begin(), variants.end(), variant) == variants.end()) {
      variants.push_back(variant);
    }
    const fs::path dir = fs::path(out_dir) / "runs" / run.name;
    if (!RunIsComplete(dir.string())) continue;
    const reports::RunReport report = reports::ReadRunReport((dir / "report.json").string());
    for (const auto& [mode, r] : report.runs) {
      if (std::find(modes.begin(), modes.end(), mode) == modes.end()) modes.push_back(mode);
      AblationRow& row = by_key[{variant, mode}];
      row.variant = variant;
      row.mode = mode;
      ++row.seeds;
      row.ate_trans_rmse_m += r.ate.trans_m.rmse;
      row.ate_trans_rmse_max_m = std::max(row.ate_trans_rmse_max_m, r.ate.trans_m.rmse);
      row.ate_rot_rmse_deg += r.ate.rot_deg.rmse;
      row.row_switches += r.row_switches.count;
    }
  }
  std::vector<AblationRow> rows;
  for (const std::string& v : variants) {
    for (const std::string& m : modes) {
      auto it = by_key.find({v, m});
      if (it == by_key.end()) continue;
      AblationRow r = it->second;
      r.ate_trans_rmse_m /= r.seeds;
      r.ate_rot_rmse_deg /= r.seeds;
      r.row_switches /= r.seeds;
      rows.push_back(r);
    }
  }
  std::string csv =
      "variant,mode,seeds,ate_trans_rmse_m,ate_trans_rmse_max_m,ate_rot_rmse_deg,row_switches\n";
  std::string md =
      "| variant | mode | seeds | ATE RMSE [m] (mean / worst) | rotation RMSE [deg] | row switches "
      "(mean) |\n"
      "| --- | --- | --- | --- | --- | --- |\n";
  for (const AblationRow& r : rows) {
    csv += r.variant + "," + r.mode + "," + std::to_string(r.seeds) + "," +
           FormatNumber(r.ate_trans_rmse_m, 4) + "," + FormatNumber(r.ate_trans_rmse_max_m, 4) +
           "," + FormatNumber(r.ate_rot_rmse_deg, 3) + "," + FormatNumber(r.row_switches, 2) + "\n";
    md += "| " + r.variant + " | " + r.mode + " | " + std::to_string(r.seeds) + " | " +
          FormatNumber(r.ate_trans_rmse_m, 3) + " / " + FormatNumber(r.ate_trans_rmse_max_m, 3) +
          " | " + FormatNumber(r.ate_rot_rmse_deg, 2) + " | " + FormatNumber(r.row_switches, 1) +
          " |\n";
  }
  reports::WriteFileAtomic((fs::path(out_dir) / "ablation.csv").string(), csv);
  reports::WriteFileAtomic((fs::path(out_dir) / "ablation.md").string(), md);
  if (!rows.empty()) {
    WritePicture(rows, variants, modes, title, (fs::path(out_dir) / "ablation.png").string());
  }
  return rows;
}

}  // namespace harness
