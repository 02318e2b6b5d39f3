// realism.json, realism.md and realism.png of `glio realism`.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "harness/realism_stats.h"
#include "reports/plots.h"
#include "reports/raster.h"

namespace harness {
namespace {

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::string Simulated(const RealismStat& s) {
  if (!s.measured) return "off";
  const double a = std::abs(s.simulated);
  const int decimals = a == 0.0     ? 0
                       : a >= 100.0 ? 0
                       : a >= 10.0  ? 1
                       : a >= 1.0   ? 2
                       : a >= 0.01  ? 3
                                    : 5;
  return FormatNumber(s.simulated, decimals) + (s.unit.empty() ? "" : " " + s.unit);
}

std::string Markdown(const RealismReport& r) {
  std::string md = "# Realism report: " + r.scenario + " (seed " + std::to_string(r.seed) + ", " +
                   FormatNumber(r.duration_s, 0) + " s simulated)\n\n";
  md +=
      "Each statistic of the simulation beside the published figure its model claims to "
      "reproduce. \"off\": the effect is switched off in this scenario.\n\n";
  md += "| group | statistic | simulated | published | source |\n| --- | --- | --- | --- | --- |\n";
  for (const RealismStat& s : r.stats) {
    md += "| " + s.group + " | " + s.name + " | " + Simulated(s) + " | " + s.published + " | " +
          s.source + " |\n";
  }
  return md;
}

// Panel frame: axes box, title, ticks drawn by the caller.
struct Panel {
  double x0, y0, x1, y1;
  Eigen::Vector2d Map(double u, double v) const {  // u, v in [0, 1]
    return {x0 + u * (x1 - x0), y1 - v * (y1 - y0)};
  }
};

void Frame(reports::Canvas* c,
           const Panel& p,
           const std::string& title,
           const std::string& xl,
           const std::string& yl) {
  c->StrokeRect(p.x0, p.y0, p.x1, p.y1, reports::palette::kGrey, 1.5);
  reports::TextStyle t;
  t.scale = 2.4;
  c->DrawText(p.x0, p.y0 - 34, title, t);
  reports::TextStyle s;
  s.scale = 1.8;
  s.color = reports::palette::kGrey;
  s.align = reports::TextAlign::kCentre;
  c->DrawText(0.5 * (p.x0 + p.x1), p.y1 + 30, xl, s);
  s.align = reports::TextAlign::kLeft;
  c->DrawText(p.x0 + 6, p.y0 + 6, yl, s);
}

void DepthPanel(reports::Canvas* c, const Panel& p, const RealismCurves& curves) {
  Frame(c, p, "Canopy returns by relative depth r/R", "r / R (0 = crown axis, 1 = envelope)",
        "fraction of returns");
  const std::vector<double>& h = curves.canopy_depth_hist;
  const double top = std::max(0.05, h.empty() ? 0.0 : *std::max_element(h.begin(), h.end()));
  for (std::size_t i = 0; i < h.size(); ++i) {
    const Eigen::Vector2d a = p.Map(static_cast<double>(i) / 20.0 + 0.004, 0.0);
    const Eigen::Vector2d b = p.Map(static_cast<double>(i + 1) / 20.0 - 0.004, h[i] / (1.1 * top));
    c->FillRect(a.x(), b.y(), b.x(), a.y(), reports::palette::kGreen);
  }
  reports::TextStyle s;
  s.scale = 1.6;
  for (int k = 0; k <= 4; ++k) {
    const Eigen::Vector2d q = p.Map(k / 4.0, 0.0);
    c->DrawText(q.x() - 10, q.y() + 6, FormatNumber(k / 4.0, 2), s);
  }
  c->DrawText(p.x1 - 150, p.y0 + 30, "max " + FormatNumber(100.0 * top, 1) + " %", s);
}

void AllanPanel(reports::Canvas* c, const Panel& p, const RealismCurves& k) {
  Frame(c, p, "IMU Allan deviation (static record)", "averaging time [s] (log)",
        "gyro deg/h, accel ug (log)");
  if (k.allan_tau_s.empty()) return;
  const double lx0 = std::log10(k.allan_tau_s.front()), lx1 = std::log10(k.allan_tau_s.back());
  double lo = 1e9, hi = -1e9;
  for (const auto* v : {&k.allan_gyro_dph, &k.allan_accel_ug}) {
    for (double y : *v) {
      if (y > 0.0) {
        lo = std::min(lo, std::log10(y));
        hi = std::max(hi, std::log10(y));
      }
    }
  }
  lo = std::floor(lo);
  hi = std::ceil(hi);
  auto map = [&](double tau, double y) {
    return p.Map((std::log10(tau) - lx0) / (lx1 - lx0), (std::log10(y) - lo) / (hi - lo));
  };
  auto curve = [&](const std::vector<double>& y, reports::Color col, double white) {
    std::vector<Eigen::Vector2d> pts, line;
    for (std::size_t i = 0; i < y.size(); ++i) {
      if (y[i] > 0.0) pts.push_back(map(k.allan_tau_s[i], y[i]));
      line.push_back(map(k.allan_tau_s[i], white / std::sqrt(k.allan_tau_s[i])));
    }
    c->DrawDashedPolyline(line, col.WithAlpha(0.6), 2.0, 10.0, 8.0);
    c->DrawPolyline(pts, col, 3.0);
  };
  curve(k.allan_gyro_dph, reports::palette::kBlue, k.gyro_noise_dps_rthz * 3600.0);
  curve(k.allan_accel_ug, reports::palette::kVermillion, k.accel_noise_ug_rthz);
  reports::TextStyle s;
  s.scale = 1.7;
  s.color = reports::palette::kBlue;
  c->DrawText(p.x1 - 330, p.y0 + 30, "gyro z (dashed: data-sheet noise)", s);
  s.color = reports::palette::kVermillion;
  c->DrawText(p.x1 - 330, p.y0 + 52, "accel z (dashed: data-sheet noise)", s);
  s.color = reports::palette::kGrey;
  for (double e = lo; e <= hi; e += 1.0) {
    const Eigen::Vector2d q = map(k.allan_tau_s.front(), std::pow(10.0, e));
    c->DrawText(p.x0 - 52, q.y() - 8, "1e" + FormatNumber(e, 0), s);
  }
  for (double e = std::ceil(lx0); e <= lx1; e += 1.0) {
    const Eigen::Vector2d q = p.Map((e - lx0) / (lx1 - lx0), 0.0);
    c->DrawText(q.x() - 14, q.y() + 6, "1e" + FormatNumber(e, 0), s);
  }
}

void GnssPanel(reports::Canvas* c, const Panel& p, const RealismCurves& k) {
  Frame(c, p, "GNSS horizontal error by receiver state", "horizontal error [m] (log, 1 mm - 10 m)",
        "cumulative fraction");
  auto map = [&](double e, double f) {
    return p.Map((std::log10(std::max(e, 1e-3)) + 3.0) / 4.0, f);
  };
  int row = 0;
  for (const auto& [state, errors] : k.gnss_error_by_state) {
    std::vector<double> e = errors;
    std::sort(e.begin(), e.end());
    std::vector<Eigen::Vector2d> pts;
    for (std::size_t i = 0; i < e.size(); ++i)
      pts.push_back(map(e[i], (static_cast<double>(i) + 1.0) / static_cast<double>(e.size())));
    const reports::Color col = reports::GnssStateColor(state);
    c->DrawPolyline(pts, col, 3.0);
    reports::TextStyle s;
    s.scale = 1.8;
    s.color = col;
    c->DrawText(p.x0 + 12, p.y0 + 30 + 24 * row++, state + " (" + std::to_string(e.size()) + ")",
                s);
  }
  reports::TextStyle s;
  s.scale = 1.6;
  s.color = reports::palette::kGrey;
  for (int e = -3; e <= 1; ++e) {
    const Eigen::Vector2d q = map(std::pow(10.0, e), 0.0);
    c->DrawText(q.x() - 14, q.y() + 6,
                e < 0 ? FormatNumber(std::pow(10.0, e), -e) : FormatNumber(std::pow(10.0, e), 0),
                s);
  }
}

}  // namespace

void WriteRealismReport(const RealismReport& r, const std::string& dir) {
  std::filesystem::create_directories(dir);
  nlohmann::ordered_json j;
  j["schema"] = "glio.realism/1";
  j["scenario"] = r.scenario;
  j["seed"] = r.seed;
  j["duration_s"] = r.duration_s;
  for (const RealismStat& s : r.stats) {
    nlohmann::ordered_json e;
    e["group"] = s.group;
    e["name"] = s.name;
    if (s.measured) {
      e["simulated"] = s.simulated;
    } else {
      e["simulated"] = nullptr;
    }
    e["unit"] = s.unit;
    e["published"] = s.published;
    e["source"] = s.source;
    j["stats"].push_back(e);
  }
  WriteText(dir + "/realism.json", j.dump(2) + "\n");
  WriteText(dir + "/realism.md", Markdown(r));

  reports::Canvas canvas(2400, 820);
  reports::TextStyle title;
  title.scale = 3.0;
  canvas.DrawText(40, 20, "Realism: " + r.scenario + ", seed " + std::to_string(r.seed), title);
  DepthPanel(&canvas, Panel{90, 140, 760, 720}, r.curves);
  AllanPanel(&canvas, Panel{880, 140, 1560, 720}, r.curves);
  GnssPanel(&canvas, Panel{1680, 140, 2360, 720}, r.curves);
  canvas.WritePng(dir + "/realism.png");
}

}  // namespace harness
