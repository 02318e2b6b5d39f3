// sweep.json keeps the inputs of BuildSweepPlan rather than the runs themselves: reading it back
// re-derives the same runs (and re-checks their folder names) with the code a local sweep uses.
#include "harness/sweep_manifest.h"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/input_error.h"
#include "reports/tum_io.h"

namespace harness {

namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

// The value of `key` in `j` as T, or an glio::InputError naming the file and the key.
template <typename T>
T Get(const Json& j, const char* key, const std::string& file) {
  if (!j.is_object() || !j.contains(key)) {
    throw glio::InputError(fmt::format("{}: missing key '{}'", file, key));
  }
  try {
    return j.at(key).get<T>();
  } catch (const Json::exception&) {
    throw glio::InputError(fmt::format("{}: key '{}' has the wrong type", file, key));
  }
}

}  // namespace

void WriteSweepPlanFile(const SweepPlan& plan,
                        const std::string& title,
                        const std::string& out_dir) {
  Json j;
  j["schema"] = kSweepPlanSchema;
  j["title"] = title;
  j["scenario"] = plan.scenario_path;
  j["sets"] = plan.base_sets;
  j["axes"] = Json::array();
  for (const SweepAxis& a : plan.axes) j["axes"].push_back({{"key", a.key}, {"values", a.values}});
  j["base_seed"] = plan.seeds.empty() ? 1 : plan.seeds.front();
  j["num_seeds"] = plan.seeds.size();
  j["run_args"] = plan.run_args;
  reports::WriteFileAtomic((fs::path(out_dir) / "sweep.json").string(), j.dump(2) + "\n");
}

StoredSweep ReadSweepPlanFile(const std::string& out_dir) {
  const std::string file = (fs::path(out_dir) / "sweep.json").string();
  std::ifstream in(file);
  if (!in) {
    throw glio::InputError(
        fmt::format("{}: not found (not a sweep folder written by glio sweep)", file));
  }
  const Json j = Json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) throw glio::InputError(fmt::format("{}: not valid JSON", file));
  const std::string schema = Get<std::string>(j, "schema", file);
  if (schema != kSweepPlanSchema) {
    throw glio::InputError(
        fmt::format("{}: schema '{}' (expected '{}')", file, schema, kSweepPlanSchema));
  }
  std::vector<SweepAxis> axes;
  for (const Json& a : Get<Json>(j, "axes", file)) {
    SweepAxis axis;
    axis.key = Get<std::string>(a, "key", file + " axes");
    axis.values = Get<std::vector<std::string>>(a, "values", file + " axes");
    if (axis.values.empty())
      throw glio::InputError(fmt::format("{}: axis '{}' has no values", file, axis.key));
    axes.push_back(std::move(axis));
  }
  const int num_seeds = Get<int>(j, "num_seeds", file);
  StoredSweep stored;
  stored.title = Get<std::string>(j, "title", file);
  try {
    stored.plan = BuildSweepPlan(Get<std::string>(j, "scenario", file),
                                 Get<std::vector<std::string>>(j, "sets", file), std::move(axes),
                                 num_seeds, Get<std::uint64_t>(j, "base_seed", file));
    if (j.contains("run_args")) {  // sweeps before --external have none
      stored.plan.run_args = Get<std::vector<std::string>>(j, "run_args", file);
    }
  } catch (const glio::InputError& e) {
    throw glio::InputError(file + ": " + e.what());
  }
  return stored;
}

std::string FormatManifest(const SweepPlan& plan, const std::string& runs_root, int threads) {
  std::string text = "# index\trun folder\tglio run arguments (tab-separated)\n";
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    const SweepRun& run = plan.runs[i];
    std::vector<std::string> args =
        RunArguments(plan, run, (fs::path(runs_root) / run.name).string(), threads);
    text += fmt::format("{}\truns/{}", i, run.name);
    for (const std::string& a : args) {
      if (a.find_first_of("\t\n\r") != std::string::npos) {
        throw glio::InputError(
            fmt::format("--backend slurm: argument '{}' of run {} holds a tab or a newline",
                        glio::OneLine(a), run.name));
      }
      text += "\t" + a;
    }
    text += "\n";
  }
  return text;
}

std::string FormatArrayIndices(const std::vector<int>& indices) {
  std::string out;
  std::size_t i = 0;
  while (i < indices.size()) {
    std::size_t j = i;
    while (j + 1 < indices.size() && indices[j + 1] == indices[j] + 1) ++j;
    if (!out.empty()) out += ",";
    out += j == i ? fmt::format("{}", indices[i]) : fmt::format("{}-{}", indices[i], indices[j]);
    i = j + 1;
  }
  return out;
}

}  // namespace harness
