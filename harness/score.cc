// Adding estimates to a run folder: read its context back, anchor, score, rewrite, redraw.
#include "harness/score.h"

#include <fmt/format.h>

#include <filesystem>

#include "common/input_error.h"
#include "harness/scenario_loader.h"
#include "metrics/metrics_anchor.h"
#include "metrics/mode_traits.h"
#include "worlds/generate.h"

namespace harness {

namespace fs = std::filesystem;

namespace {

fusion::GnssStatus StatusOf(const std::string& state) {
  if (state == "fixed") return fusion::GnssStatus::kFixed;
  if (state == "float") return fusion::GnssStatus::kFloat;
  if (state == "single") return fusion::GnssStatus::kSingle;
  return fusion::GnssStatus::kNone;
}

// Scores one estimate against the folder's truth; throws glio::InputError when it cannot be.
metrics::RunMetrics ScoreOne(const reports::RunFolder& folder,
                             const FolderContext& context,
                             const std::string& name,
                             const reports::Trajectory& anchored) {
  metrics::RunInputs inputs;
  inputs.mode = name;
  inputs.truth = &folder.truth;
  inputs.estimate = &anchored;
  inputs.lanes = context.world ? &context.world->lanes : nullptr;
  inputs.gnss = context.gnss;
  inputs.scheduled_outages = context.scheduled;
  return metrics::ComputeRunMetrics(inputs, metrics::MetricsOptions{});
}

// Replaces the mode's report and error rows, or appends them.
void PutMode(const std::string& name,
             const reports::ModeReport& report,
             const std::vector<reports::ErrorRow>& errors,
             reports::RunFolder* folder) {
  auto& runs = folder->report.runs;
  bool found = false;
  for (auto& [mode, r] : runs) {
    if (mode == name) {
      r = report;
      found = true;
    }
  }
  if (!found) runs.emplace_back(name, report);
  std::vector<reports::ErrorRow> kept;
  for (const reports::ErrorRow& e : folder->errors) {
    if (e.mode != name) kept.push_back(e);
  }
  kept.insert(kept.end(), errors.begin(), errors.end());
  folder->errors = std::move(kept);
}

void PutEstimate(const std::string& name,
                 const reports::Trajectory& anchored,
                 reports::RunFolder* folder) {
  auto& est = folder->estimates;
  for (std::size_t i = 0; i < est.size(); ++i) {
    if (est[i].first == name) est.erase(est.begin() + static_cast<std::ptrdiff_t>(i));
  }
  if (!anchored.empty()) est.emplace_back(name, anchored);
}

}  // namespace

std::vector<metrics::OutageInterval> ScheduledOutages(const Scenario& scenario) {
  std::vector<metrics::OutageInterval> out;
  for (const sim::GnssOutage& o : scenario.gnss.outages) {
    if (o.duration_s < 0.0) continue;  // 0 s: scored as the same window with no outage
    out.push_back(metrics::OutageInterval{o.start_s, o.start_s + o.duration_s, "scheduled"});
  }
  return out;
}

FolderContext ReadFolderContext(const std::string& dir, const reports::RunFolder& folder) {
  FolderContext c;
  if (!folder.scenario_yaml.empty()) {
    const std::string source = (fs::path(dir) / "scenario.yaml").string();
    c.scenario = LoadScenarioText(folder.scenario_yaml, source, "run", {}, std::nullopt);
    c.world = worlds::GenerateWorld(c.scenario->world, c.scenario->route, c.scenario->seed);
    c.scheduled = ScheduledOutages(*c.scenario);
  }
  for (const reports::GnssPoint& g : folder.gnss) {
    metrics::GnssEpochRecord e;
    e.t_s = g.t_s;
    e.status = StatusOf(g.state);
    c.gnss.push_back(e);
  }
  return c;
}

std::vector<std::pair<std::string, std::string>> AddEstimatesToRunFolder(
    const std::string& dir, const std::vector<ExtraEstimate>& estimates) {
  reports::RunFolder folder = reports::ReadRunFolder(dir);
  const FolderContext context = ReadFolderContext(dir, folder);
  std::vector<std::pair<std::string, std::string>> failed;
  for (const ExtraEstimate& x : estimates) {
    std::string failure = x.failure.value_or("");
    if (failure.empty() && x.trajectory.empty()) failure = "the estimate has no poses";
    if (failure.empty()) {
      const reports::Trajectory anchored = metrics::AnchorOnTruth(
          folder.truth, x.trajectory, metrics::DefaultAnchor(metrics::TraitsOf(x.name).uses_imu));
      try {
        const metrics::RunMetrics m = ScoreOne(folder, context, x.name, anchored);
        PutMode(x.name, m.report, m.errors, &folder);
        PutEstimate(x.name, anchored, &folder);
        continue;
      } catch (const glio::InputError& e) {
        failure = e.what();
      }
    }
    reports::ModeReport report;
    report.failure = failure;
    report.passed = false;
    PutMode(x.name, report, {}, &folder);
    PutEstimate(x.name, reports::Trajectory{}, &folder);
    failed.emplace_back(x.name, failure);
  }
  for (const auto& [mode, r] : folder.report.runs) {
    if (!r.passed) folder.report.passed = false;
  }
  reports::WriteRunFolder(dir, folder, context.world ? &*context.world : nullptr);
  return failed;
}

}  // namespace harness
