// Tests the glio CLI as a user runs it: help and version, the embedded default scenario, the
// --print-config round trip, and exit code 2 with one clear line for every class of bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/app/glio_process.h"

namespace {

using app_test::CountLines;
using app_test::RunGlio;

TEST(GlioCli, VersionAndHelpOfEveryCommandExitZero) {
  const app_test::ProcessResult version = RunGlio("--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.output.find("glio "), std::string::npos);
  const app_test::ProcessResult help = RunGlio("--help");
  EXPECT_EQ(help.exit_code, 0);
  for (const char* command : {"run", "sweep", "eval", "record", "replay", "world", "render"}) {
    const app_test::ProcessResult result = RunGlio(std::string(command) + " --help");
    EXPECT_EQ(result.exit_code, 0) << command << ": " << result.output;
    EXPECT_NE(result.output.find(std::string("glio ") + command), std::string::npos)
        << command << ": the help does not show its usage line:\n"
        << result.output;
    EXPECT_NE(help.output.find(command), std::string::npos) << command;
  }
}

TEST(GlioCli, EmbeddedDefaultScenarioLoads) {
  const app_test::ProcessResult result = RunGlio("run --print-config");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("name: quick"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("preset: vlp16"), std::string::npos) << result.output;
}

TEST(GlioCli, PrintConfigRoundTripsForEveryScenarioFile) {
  const std::filesystem::path dir = app_test::ScratchDir("print_config_round_trip");
  std::vector<std::filesystem::path> files;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(GLIO_SOURCE_DIR) + "/scenarios")) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  }
  ASSERT_FALSE(files.empty());
  for (const std::filesystem::path& file : files) {
    const app_test::ProcessResult first =
        RunGlio("run '" + file.string() + "' --print-config --set world.rows=4 --seed 7");
    ASSERT_EQ(first.exit_code, 0) << file << ": " << first.output;
    EXPECT_NE(first.output.find("seed: 7\n"), std::string::npos) << file;
    EXPECT_NE(first.output.find("  rows: 4\n"), std::string::npos) << file;
    const std::filesystem::path printed = dir / file.filename();
    app_test::WriteText(printed, first.output);
    const app_test::ProcessResult second = RunGlio("run '" + printed.string() + "' --print-config");
    ASSERT_EQ(second.exit_code, 0) << file << ": " << second.output;
    EXPECT_EQ(first.output, second.output) << file;
  }
}

TEST(GlioCli, SetAppendsListElementsWithDefaults) {
  const app_test::ProcessResult result = RunGlio(
      "run --print-config --set duration_s=120 --set gnss.outages.0.duration_s=60 "
      "--set gnss.outages.0.start_s=20 --set gnss.outages.1.start_s=90");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("- start_s: 20.0\n      duration_s: 60.0"), std::string::npos)
      << result.output;
  EXPECT_NE(result.output.find("- start_s: 90.0\n      duration_s: 0.0"), std::string::npos)
      << result.output;
}

struct BadInput {
  const char* label;
  const char* yaml;      // written to bad.yaml if not null
  const char* args;      // after "run"; bad.yaml is the scenario when yaml is set
  const char* expected;  // substring of the one error line
};

// The parameter as gtest prints it in the test's name (else the struct's bytes: pointers).
void PrintTo(const BadInput& input, std::ostream* os) { *os << input.label; }

class GlioCliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(GlioCliBadInput, ExitsTwoWithOneClearLine) {
  const BadInput& input = GetParam();
  std::string args = std::string("run ") + input.args;
  if (input.yaml != nullptr) {
    const std::filesystem::path dir = app_test::ScratchDir(std::string("bad_") + input.label);
    app_test::WriteText(dir / "bad.yaml", input.yaml);
    args = "run '" + (dir / "bad.yaml").string() + "' " + input.args;
  }
  const app_test::ProcessResult result = RunGlio(args);
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_EQ(CountLines(result.output), 1) << result.output;
  EXPECT_EQ(result.output.rfind("error: ", 0), 0u) << result.output;
  EXPECT_NE(result.output.find(input.expected), std::string::npos)
      << "expected '" << input.expected << "' in: " << result.output;
}

INSTANTIATE_TEST_SUITE_P(
    AllClasses,
    GlioCliBadInput,
    ::testing::Values(
        BadInput{"unknown_key", "world:\n  rows: 4\n  row_spacng_m: 3.0\n", "",
                 "bad.yaml:3: unknown key 'world.row_spacng_m' (did you mean "
                 "'world.row_spacing_m'?)"},
        BadInput{"unknown_section", "wrld:\n  rows: 4\n", "",
                 "bad.yaml:1: unknown key 'wrld' (did you mean 'world'?)"},
        BadInput{"wrong_type", "world:\n  rows: 4\n  row_length_m: abc\n", "",
                 "bad.yaml:3: world.row_length_m: expected a number, got 'abc'"},
        BadInput{"not_an_integer", "world:\n  rows: 2.5\n", "",
                 "bad.yaml:2: world.rows: expected an integer, got '2.5'"},
        BadInput{"out_of_range", "world:\n  canopy_porosity: 1.5\n", "",
                 "bad.yaml:2: world.canopy_porosity must be in [0.0, 1.0], got 1.5"},
        BadInput{"bad_choice", "lidar:\n  preset: vlp32\n", "",
                 "bad.yaml:2: lidar.preset: expected one of rs_ruby_plus_128|vlp16"},
        BadInput{"bad_mode_in_list", "run:\n  modes: [glio, kiss]\n", "",
                 "run.modes.1: expected one of glio|lio|lo|gnss, got 'kiss'"},
        BadInput{"section_not_a_map", "world: 3\n", "", "bad.yaml:1: world: expected a map"},
        BadInput{"list_not_a_list", "gnss:\n  outages: 5\n", "",
                 "bad.yaml:2: gnss.outages: expected a list"},
        BadInput{"duplicate_key", "seed: 1\nseed: 2\n", "",
                 "bad.yaml:2: duplicate key 'seed' (first at line 1)"},
        BadInput{"overlapping_outages",
                 "duration_s: 100\ngnss:\n  outages:\n    - {start_s: 10, duration_s: 20}\n"
                 "    - {start_s: 20, duration_s: 5}\n",
                 "", "overlap"},
        BadInput{"outage_past_duration",
                 "duration_s: 60\ngnss:\n  outages:\n    - {start_s: 50, duration_s: 20}\n", "",
                 "ends after duration_s"},
        BadInput{"cross_field_rule", "world:\n  rows: 1\n", "", "bad.yaml:2: world.rows"},
        BadInput{"yaml_syntax", "world:\n  rows: [1\n", "", "bad.yaml:3: YAML syntax error"},
        BadInput{"top_level_not_a_map", "- 1\n- 2\n", "", "expected a map of scenario keys"},
        BadInput{"missing_file", nullptr, "scenarios/does_not_exist.yaml",
                 "scenarios/does_not_exist.yaml: cannot read scenario: no such file"},
        BadInput{"set_unknown_key", nullptr, "--set world.row_spacng_m=3",
                 "--set world.row_spacng_m=3: unknown key 'world.row_spacng_m' (did you mean "
                 "'world.row_spacing_m'?)"},
        BadInput{"set_wrong_type", nullptr, "--set world.rows=many",
                 "--set world.rows: expected an integer, got 'many'"},
        BadInput{"set_out_of_range", nullptr, "--set imu.rate_hz=5000",
                 "--set imu.rate_hz must be in ["},
        BadInput{"set_no_equals", nullptr, "--set world.rows",
                 "--set world.rows: expected KEY=VALUE"},
        BadInput{"set_list_index_gap", nullptr, "--set gnss.outages.3.duration_s=5",
                 "--set gnss.outages.3.duration_s: list index 3 is out of range"},
        BadInput{"set_list_index_text", nullptr, "--set gnss.outages.first.duration_s=5",
                 "expected a list index"},
        BadInput{"set_outage_past_duration", nullptr, "--set gnss.outages.0.duration_s=600",
                 "--set gnss.outages.0.duration_s=600: gnss.outages"},
        BadInput{"bad_seed", nullptr, "--seed abc",
                 "--seed: expected a non-negative integer, got 'abc'"},
        BadInput{"negative_seed", nullptr, "--seed -3", "--seed: expected a non-negative integer"},
        BadInput{"unknown_flag", nullptr, "--frobnicate", "--frobnicate"}),
    [](const ::testing::TestParamInfo<BadInput>& param_info) {
      return std::string(param_info.param.label);
    });

TEST(GlioCli, RenderOfAMissingRunFolderIsBadInput) {
  const app_test::ProcessResult result = RunGlio("render /tmp/no_such_glio_run_dir");
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("/tmp/no_such_glio_run_dir"), std::string::npos) << result.output;
}

TEST(GlioCli, SweepWithABadVaryIsBadInput) {
  const app_test::ProcessResult result =
      RunGlio("sweep scenarios/quick.yaml --vary world.rows --out /tmp/glio_bad_sweep");
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("--vary 'world.rows'"), std::string::npos) << result.output;
}

TEST(GlioCli, SweepWithAnUnknownKeyIsBadInputBeforeAnyRun) {
  const app_test::ProcessResult result = RunGlio(
      "sweep scenarios/quick.yaml --vary world.row_spacng_m=3,4 --out /tmp/glio_bad_sweep2");
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("row_spacing_m"), std::string::npos) << result.output;
}

TEST(GlioCli, NoSubcommandIsBadInput) {
  const app_test::ProcessResult result = RunGlio("");
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("subcommand"), std::string::npos) << result.output;
}

}  // namespace
