// Run folder writer, reader and re-renderer.
#include "reports/run_folder.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "reports/html.h"
#include "reports/plots.h"
#include "reports/plots_run.h"

namespace reports {

namespace fs = std::filesystem;

namespace {

// Healthy fixes: accepted by the core when it said so, else RTK fixed or float.
bool Healthy(const GnssPoint& g) {
  if (g.accepted >= 0) return g.accepted == 1;
  return g.state == "fixed" || g.state == "float";
}

std::string Join(const std::string& dir, const std::string& name) {
  return (fs::path(dir) / name).string();
}

void DrawImages(const std::string& dir, const RunFolder& run, const worlds::World* world) {
  TrajectoryPlot tp;
  tp.title = fmt::format("{}: trajectories (seed {})", run.report.scenario, run.report.seed);
  tp.world = world;
  tp.truth = run.truth;
  tp.estimates = run.estimates;
  tp.gnss = run.gnss;
  tp.outages = OutageIntervals(run.report);
  for (const auto& [mode, m] : run.report.runs) {
    tp.row_switches.emplace_back(mode, m.row_switches.events);
  }
  WriteTrajectoryPng(tp, Join(dir, "trajectory.png"));

  ErrorsPlot ep;
  ep.title = fmt::format("{}: error vs time (seed {})", run.report.scenario, run.report.seed);
  ep.rows = run.errors;
  ep.outages = tp.outages;
  WriteErrorsPng(ep, Join(dir, "errors.png"));

  RunFigures figures;
  figures.title = fmt::format("{} (seed {})", run.report.scenario, run.report.seed);
  figures.world = world;
  figures.truth = run.truth;
  figures.estimates = run.estimates;
  figures.errors = run.errors;
  figures.report = &run.report;
  WriteRunFigures(figures, dir);
}

void WriteHtml(const std::string& dir, const RunFolder& run) {
  RunPage page;
  page.report = run.report;
  page.scenario_yaml = run.scenario_yaml;
  for (const char* img : {"trajectory.png", "error_map.png", "errors.png", "track.png", "poses.png",
                          "rpe.png", "scene.png", "map.png"}) {
    if (fs::exists(Join(dir, img))) page.images.push_back(img);
  }
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    const std::string ext = entry.path().extension().string();
    if (ext == ".tum" || ext == ".csv" || ext == ".json" || ext == ".yaml")
      page.files.push_back(name);
  }
  std::sort(page.files.begin(), page.files.end());
  WriteFileAtomic(Join(dir, "index.html"), RenderRunHtml(page));
}

}  // namespace

std::string EstimateFileName(const std::string& mode, std::size_t mode_count) {
  return mode_count <= 1 ? std::string("est.tum") : fmt::format("est_{}.tum", mode);
}

void WriteRunFolder(const std::string& dir, const RunFolder& run, const worlds::World* world) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot create folder ({})", dir, ec.message()));

  // A stale report.json would mark the run finished before it is: remove it first. So are the
  // estimates of a previous run into the same folder (another mode set): est*.tum not written
  // now would stand beside the new report as if they belonged to it.
  fs::remove(Join(dir, "report.json"), ec);
  // Named by the report's mode count, as ReadRunFolder reads them (a failed mode has no file).
  const std::size_t modes = std::max(run.report.runs.size(), run.estimates.size());
  std::vector<std::string> keep;
  for (const auto& [mode, est] : run.estimates) keep.push_back(EstimateFileName(mode, modes));
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    const bool estimate = name.rfind("est", 0) == 0 && entry.path().extension() == ".tum";
    if (estimate && std::find(keep.begin(), keep.end(), name) == keep.end()) {
      fs::remove(entry.path(), ec);
    }
  }
  WriteTum(Join(dir, "gt.tum"), run.truth);
  for (const auto& [mode, est] : run.estimates) {
    WriteTum(Join(dir, EstimateFileName(mode, modes)), est);
  }
  Trajectory healthy;
  for (const GnssPoint& g : run.gnss) {
    if (Healthy(g)) healthy.Push(g.t_s, g.position_m, Eigen::Quaterniond::Identity());
  }
  WriteTum(Join(dir, "gnss.tum"), healthy);
  WriteGnssCsv(Join(dir, "gnss_fixes.csv"), run.gnss);
  WriteErrorsCsv(Join(dir, "errors.csv"), run.errors);
  if (!run.scenario_yaml.empty()) WriteFileAtomic(Join(dir, "scenario.yaml"), run.scenario_yaml);
  DrawImages(dir, run, world);
  WriteRunReport(Join(dir, "report.json"), run.report);
  WriteHtml(dir, run);
}

RunFolder ReadRunFolder(const std::string& dir) {
  RunFolder run;
  run.report = ReadRunReport(Join(dir, "report.json"));
  run.truth = ReadTum(Join(dir, "gt.tum"));
  for (const auto& [mode, m] : run.report.runs) {
    const std::string path = Join(dir, EstimateFileName(mode, run.report.runs.size()));
    if (fs::exists(path)) run.estimates.emplace_back(mode, ReadTum(path));
  }
  if (fs::exists(Join(dir, "gnss_fixes.csv"))) run.gnss = ReadGnssCsv(Join(dir, "gnss_fixes.csv"));
  if (fs::exists(Join(dir, "errors.csv"))) run.errors = ReadErrorsCsv(Join(dir, "errors.csv"));
  const std::string yaml = Join(dir, "scenario.yaml");
  if (fs::exists(yaml)) {
    std::ifstream in(yaml);
    std::stringstream buffer;
    buffer << in.rdbuf();
    run.scenario_yaml = buffer.str();
  }
  return run;
}

void RenderRunFolder(const std::string& dir, const worlds::World* world) {
  const RunFolder run = ReadRunFolder(dir);
  DrawImages(dir, run, world);
  WriteHtml(dir, run);
}

}  // namespace reports
