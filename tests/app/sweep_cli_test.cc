// glio sweep as a user runs it: the grid x seeds is run in parallel child processes, a restart
// runs nothing twice, a removed run is redone once, and sweep.csv has a row per run and mode.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "glio_process.h"

namespace {

int CountFileLines(const std::filesystem::path& path) {
  std::ifstream in(path);
  int n = 0;
  std::string line;
  while (std::getline(in, line)) ++n;
  return n;
}

TEST(GlioSweep, RunsTheGridOnceAndResumes) {
  const std::filesystem::path out = app_test::ScratchDir("sweep_resume");
  const std::string args =
      "sweep scenarios/quick.yaml --set duration_s=6 --set lidar.max_range_m=30 "
      "--vary gnss.rate_hz=5,10 --seeds 2 -j 2 --out '" +
      out.string() + "'";
  const app_test::ProcessResult first = app_test::RunGlio(args);
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_NE(first.output.find("4 runs done (0 already complete), 0 failed"), std::string::npos)
      << first.output;
  // Header + one row per run (one mode each).
  EXPECT_EQ(CountFileLines(out / "sweep.csv"), 5);
  EXPECT_TRUE(std::filesystem::exists(out / "index.html"));
  EXPECT_TRUE(std::filesystem::exists(out / "sweep.png"));

  // A restart finds every run complete and runs none again.
  const app_test::ProcessResult second = app_test::RunGlio(args);
  ASSERT_EQ(second.exit_code, 0) << second.output;
  EXPECT_NE(second.output.find("0 runs done (4 already complete)"), std::string::npos)
      << second.output;

  // A run whose report.json is missing (a killed run) is redone, and only that one.
  std::filesystem::remove(out / "runs" / "gnss.rate_hz=10__seed-2" / "report.json");
  const app_test::ProcessResult third = app_test::RunGlio(args);
  ASSERT_EQ(third.exit_code, 0) << third.output;
  EXPECT_NE(third.output.find("1 runs done (3 already complete)"), std::string::npos)
      << third.output;
}

// Without --vary a sweep runs the scenario itself over the seeds: one run folder per seed, and
// sweep.csv and index.html summarise them; with one seed there is nothing to sweep (exit 2).
TEST(GlioSweep, SeedsAloneAreASweep) {
  const std::filesystem::path out = app_test::ScratchDir("sweep_seeds");
  const app_test::ProcessResult result = app_test::RunGlio(
      "sweep scenarios/quick.yaml --set duration_s=5 --set lidar.max_range_m=30 --seed 3 "
      "--seeds 2 -j 2 --out '" +
      out.string() + "'");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("2 runs done (0 already complete), 0 failed"), std::string::npos)
      << result.output;
  EXPECT_TRUE(std::filesystem::exists(out / "runs" / "seed-3" / "report.json"));
  EXPECT_TRUE(std::filesystem::exists(out / "runs" / "seed-4" / "report.json"));
  EXPECT_EQ(CountFileLines(out / "sweep.csv"), 3);
  EXPECT_TRUE(std::filesystem::exists(out / "index.html"));

  const app_test::ProcessResult one =
      app_test::RunGlio("sweep scenarios/quick.yaml --out '" + out.string() + "_one'");
  EXPECT_EQ(one.exit_code, 2) << one.output;
  EXPECT_NE(one.output.find("--seeds K (K >= 2)"), std::string::npos) << one.output;
  EXPECT_FALSE(std::filesystem::exists(out.string() + "_one"));
}

}  // namespace
