// Tests the scenario loader in-process: the embedded default, every scenario file, --set and
// --seed overrides (list append), the YAML print/load round trip, and error messages that name
// the line and key.
#include "harness/scenario_loader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

namespace {

using glio::InputError;
using harness::LoadScenario;
using harness::LoadScenarioText;

std::string ErrorOf(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  try {
    LoadScenarioText(yaml, "t.yaml", "t", sets, std::nullopt);
  } catch (const glio::InputError& e) {
    EXPECT_EQ(e.exit_code(), 2);
    return e.what();
  }
  return "";
}

TEST(ScenarioLoader, EmbeddedDefaultIsQuickYaml) {
  const harness::Scenario embedded = LoadScenario("", {}, std::nullopt);
  const harness::Scenario file =
      LoadScenario(std::string(GLIO_SOURCE_DIR) + "/scenarios/quick.yaml", {}, std::nullopt);
  EXPECT_EQ(embedded.name, "quick");
  EXPECT_EQ(embedded.lidar.preset, "vlp16");
  EXPECT_EQ(harness::ScenarioToYaml(embedded), harness::ScenarioToYaml(file));
}

TEST(ScenarioLoader, EveryScenarioFileLoadsAndRoundTrips) {
  int count = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(GLIO_SOURCE_DIR) + "/scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    const harness::Scenario scenario = LoadScenario(entry.path().string(), {}, std::nullopt);
    EXPECT_EQ(scenario.name, entry.path().stem().string()) << entry.path();
    const std::string yaml = harness::ScenarioToYaml(scenario);
    const harness::Scenario again = LoadScenarioText(yaml, "printed", "x", {}, std::nullopt);
    EXPECT_EQ(harness::ScenarioToYaml(again), yaml) << entry.path();
  }
  EXPECT_GE(count, 10);
}

TEST(ScenarioLoader, EmptyTextGivesDefaultsAndTheDefaultName) {
  const harness::Scenario scenario = LoadScenarioText("", "empty.yaml", "empty", {}, std::nullopt);
  const harness::Scenario defaults;
  EXPECT_EQ(scenario.name, "empty");
  EXPECT_EQ(scenario.world.rows, defaults.world.rows);
  EXPECT_EQ(scenario.source, "empty.yaml");
}

TEST(ScenarioLoader, PrintedYamlNamesEveryKey) {
  const std::string yaml = harness::ScenarioToYaml(harness::Scenario{});
  for (std::string key : harness::ScenarioKeys()) {
    if (key.find(".N.") != std::string::npos) continue;  // list elements: none by default
    const std::string leaf = key.substr(key.rfind('.') + 1);
    EXPECT_NE(yaml.find(leaf + ":"), std::string::npos) << key;
  }
}

TEST(ScenarioLoader, SetAndSeedOverrideInOrder) {
  const harness::Scenario s = LoadScenarioText(
      "duration_s: 100\nworld:\n  rows: 4\n", "t.yaml", "t",
      {"world.rows=5", "world.rows=6", "gnss.outages.0.duration_s=10", "gnss.outages.0.start_s=30",
       "gnss.outages.1.start_s=50", "fusion.mode=lio", "run.modes=glio,lo", "name=renamed"},
      7);
  EXPECT_EQ(s.world.rows, 6);
  EXPECT_EQ(s.seed, 7u);
  ASSERT_EQ(s.gnss.outages.size(), 2u);
  EXPECT_DOUBLE_EQ(s.gnss.outages[0].start_s, 30.0);
  EXPECT_DOUBLE_EQ(s.gnss.outages[0].duration_s, 10.0);
  EXPECT_DOUBLE_EQ(s.gnss.outages[1].start_s, 50.0);
  EXPECT_DOUBLE_EQ(s.gnss.outages[1].duration_s, sim::GnssOutage{}.duration_s);
  EXPECT_EQ(s.fusion.mode, fusion::Mode::kLio);
  EXPECT_EQ(s.modes, (std::vector<std::string>{"glio", "lo"}));
  EXPECT_EQ(s.name, "renamed");
}

TEST(ScenarioLoader, ExpectIsPerMode) {
  const harness::Scenario s = LoadScenarioText(
      "expect:\n  glio: {ate_trans_rmse_m_max: 0.05, row_switches_max: 0}\n"
      "  lio: {ate_trans_rmse_m_max: 0.5}\n",
      "t.yaml", "t", {}, std::nullopt);
  EXPECT_DOUBLE_EQ(s.expect.For("glio").ate_trans_rmse_m_max, 0.05);
  EXPECT_EQ(s.expect.For("glio").row_switches_max, 0);
  EXPECT_DOUBLE_EQ(s.expect.For("lio").ate_trans_rmse_m_max, 0.5);
  EXPECT_LT(s.expect.For("lo").ate_trans_rmse_m_max, 0.0);
}

TEST(ScenarioLoader, ErrorsNameLineKeyAndExpectation) {
  EXPECT_EQ(ErrorOf("seed: 1\nworld:\n  row_spacng_m: 3.0\n"),
            "t.yaml:3: unknown key 'world.row_spacng_m' (did you mean 'world.row_spacing_m'?)");
  EXPECT_EQ(ErrorOf("world:\n  terrain:\n    amplitude_m: x\n"),
            "t.yaml:3: world.terrain.amplitude_m: expected a number, got 'x'");
  EXPECT_EQ(ErrorOf("robot:\n  route: zigzag\n"),
            "t.yaml:2: robot.route: expected one of serpentine|single_row, got 'zigzag'");
  EXPECT_EQ(ErrorOf("gnss:\n  outages:\n    - {start_s: 1, lenght_s: 2}\n")
                .rfind("t.yaml:3: unknown key 'gnss.outages.0.lenght_s'", 0),
            0u);
  EXPECT_EQ(ErrorOf("seed: -1\n"), "t.yaml:1: seed: expected a non-negative integer, got '-1'");
  EXPECT_EQ(ErrorOf("duration_s: 0.5\n"),
            "t.yaml:1: duration_s must be in [1.0, 36000.0], got 0.5");
  EXPECT_EQ(ErrorOf("world:\n  rows: 3\n  rows: 4\n"),
            "t.yaml:3: duplicate key 'world.rows' (first at line 2)");
  EXPECT_EQ(ErrorOf("run:\n  modes: []\n"),
            "t.yaml:2: run.modes must name at least one of glio|lio|lo");
  EXPECT_EQ(ErrorOf("", {"gnss.outages.0.start_s"}),
            "--set gnss.outages.0.start_s: expected KEY=VALUE, e.g. --set world.rows=4");
  EXPECT_EQ(ErrorOf("", {"world.terrain=3"}),
            "--set world.terrain is a section: set one of its keys, e.g. --set "
            "world.terrain.<key>=VALUE");
  EXPECT_NE(ErrorOf("", {"gnss.outages.2.start_s=1"}).find("list index 2 is out of range"),
            std::string::npos);
  EXPECT_EQ(ErrorOf("", {"gnss.outages.0.duraton_s=3"}),
            "--set gnss.outages.0.duraton_s=3: unknown key 'gnss.outages.0.duraton_s' (did you "
            "mean 'gnss.outages.0.duration_s'?)");
}

TEST(ScenarioLoader, NoKeyIsSilentlyIgnoredAtAnyDepth) {
  // A typo at each level of nesting is an error, and the message names the full key path.
  for (const std::string& key : harness::ScenarioKeys()) {
    if (key.find(".N.") != std::string::npos) continue;
    std::string yaml;
    std::string indent;
    std::size_t begin = 0;
    while (true) {
      const std::size_t dot = key.find('.', begin);
      if (dot == std::string::npos) break;
      yaml += indent + key.substr(begin, dot - begin) + ":\n";
      indent += "  ";
      begin = dot + 1;
    }
    yaml += indent + key.substr(begin) + "_typo: 1\n";
    const std::string error = ErrorOf(yaml);
    EXPECT_NE(error.find("unknown key '" + key + "_typo'"), std::string::npos)
        << key << ": " << error;
  }
}

// A scenario's name names its run folder: it is a name, never a path.
TEST(ScenarioLoader, NameIsANameNeverAPath) {
  for (const std::string& name :
       {std::string("../../escape"), std::string(".."), std::string("."), std::string("a/b"),
        std::string("a\\\\b"), std::string("tab\\there"), std::string(101, 'n')}) {
    const std::string error = ErrorOf("name: \"" + name + "\"\n");
    EXPECT_EQ(error.rfind("t.yaml:1: name must", 0), 0u) << name << ": " << error;
  }
  EXPECT_EQ(ErrorOf("name: my-run_2.b\n"), "");
  // A 10 MB name is not echoed in full.
  const std::string error = ErrorOf("name: " + std::string(10 * 1024 * 1024, 'x') + "\n");
  EXPECT_LT(error.size(), 300u);
  EXPECT_NE(error.find("at most 100 characters"), std::string::npos);
  // --set name=.. as well.
  EXPECT_EQ(ErrorOf("", {"name=.."}).rfind("--set name=..: name must", 0), 0u)
      << ErrorOf("", {"name=.."});
}

TEST(ScenarioLoader, ASecondYamlDocumentIsAnError) {
  const std::string error = ErrorOf("seed: 1\n---\nworld: {rows: 99999}\n");
  EXPECT_EQ(error.rfind("t.yaml:2: a scenario is one YAML document", 0), 0u) << error;
  EXPECT_EQ(ErrorOf("---\nseed: 1\n"), "");  // one document with a leading marker is fine
  // A stray ',' after the document: yaml-cpp's LoadAll looped forever on it (fuzz_scenario).
  EXPECT_EQ(ErrorOf("# comment\n,\n").rfind("t.yaml:", 0), 0u) << ErrorOf("# comment\n,\n");
}

TEST(ScenarioLoader, DurationTooShortToScoreIsRejectedAtLoad) {
  // Before: 1-3.3 s passed validation and the run failed in the metrics ("same clock").
  for (const char* d : {"1.0", "3.3", "3.9"}) {
    const std::string error = ErrorOf(std::string("duration_s: ") + d + "\n");
    EXPECT_EQ(error.rfind("t.yaml:1: duration_s must be at least", 0), 0u) << d << ": " << error;
  }
  EXPECT_EQ(ErrorOf("duration_s: 4.0\n"), "");
  EXPECT_EQ(ErrorOf("duration_s: 2.5\nfusion:\n  imu_calibration_s: 1.0\n"), "");
}

}  // namespace

TEST(ScenarioLoader, SetClearsAndReplacesAList) {
  const std::string yaml = "gnss:\n  outages:\n    - {start_s: 30, duration_s: 60}\n";
  const harness::Scenario cleared =
      LoadScenarioText(yaml, "t.yaml", "t", {"gnss.outages=[]"}, std::nullopt);
  EXPECT_TRUE(cleared.gnss.outages.empty());
  const harness::Scenario replaced = LoadScenarioText(
      yaml, "t.yaml", "t",
      {"gnss.outages=[{start_s: 5, duration_s: 2}, {start_s: 20}]", "gnss.outages.1.duration_s=7"},
      std::nullopt);
  ASSERT_EQ(replaced.gnss.outages.size(), 2u);
  EXPECT_DOUBLE_EQ(replaced.gnss.outages[0].start_s, 5.0);
  EXPECT_DOUBLE_EQ(replaced.gnss.outages[0].duration_s, 2.0);
  EXPECT_DOUBLE_EQ(replaced.gnss.outages[1].start_s, 20.0);
  EXPECT_DOUBLE_EQ(replaced.gnss.outages[1].duration_s, 7.0);
  const harness::Scenario no_faults =
      LoadScenarioText("faults:\n  - {kind: imu_gap, start_s: 3, duration_s: 1}\n", "t.yaml", "t",
                       {"faults=[]"}, std::nullopt);
  EXPECT_TRUE(no_faults.faults.empty());

  EXPECT_EQ(ErrorOf(yaml, {"gnss.outages=[{start_s: 5, lenght_s: 2}]"}),
            "--set gnss.outages=[{start_s: 5, lenght_s: 2}]: element 0 has an unknown key "
            "'lenght_s'");
  EXPECT_EQ(ErrorOf(yaml, {"gnss.outages=none"})
                .rfind("--set gnss.outages: expected a list of "
                       "maps, e.g. --set gnss.outages=[] (clear)",
                       0),
            0u);
  EXPECT_EQ(ErrorOf(yaml, {"gnss.outages=[{start_s: x}]"}),
            "--set gnss.outages.0.start_s: expected a number, got 'x'");
}
