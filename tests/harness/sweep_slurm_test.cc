// Tests the files of a Slurm sweep that need no cluster: sweep.json round trip, manifest.tsv
// lines, the --array list, the batch script's #SBATCH lines, parsing squeue/sacct task states.
#include "harness/sweep_slurm.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "common/input_error.h"
#include "harness/sweep_manifest.h"

namespace harness {
namespace {

namespace fs = std::filesystem;

fs::path Scratch(const std::string& name) {
  const fs::path dir = fs::path(GLIO_BINARY_DIR) / "test_scratch" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

SweepPlan QuickGridPlan() {
  return BuildSweepPlan("scenarios/quick.yaml", {"duration_s=4"},
                        {ParseVary("gnss.rate_hz=5,10"), ParseVary("world.rows=2,3,4")}, 2, 7);
}

TEST(SweepPlanFile, RoundTripGivesTheSameRuns) {
  const fs::path dir = Scratch("sweep_plan_file");
  const SweepPlan plan = QuickGridPlan();
  WriteSweepPlanFile(plan, "quick", dir.string());
  const StoredSweep back = ReadSweepPlanFile(dir.string());
  EXPECT_EQ(back.title, "quick");
  EXPECT_EQ(back.plan.scenario_path, plan.scenario_path);
  EXPECT_EQ(back.plan.base_sets, plan.base_sets);
  ASSERT_EQ(back.plan.runs.size(), plan.runs.size());
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    EXPECT_EQ(back.plan.runs[i].name, plan.runs[i].name) << "run " << i;
    EXPECT_EQ(back.plan.runs[i].seed, plan.runs[i].seed) << "run " << i;
    EXPECT_EQ(back.plan.runs[i].sets, plan.runs[i].sets) << "run " << i;
  }
}

TEST(SweepPlanFile, MissingOrMalformedNamesTheFile) {
  const fs::path dir = Scratch("sweep_plan_file_bad");
  EXPECT_THROW(ReadSweepPlanFile(dir.string()), glio::InputError);
  for (const std::string text :
       {"{", "[]", R"({"schema":"glio.sweep/1"})", R"({"schema":"other/1","axes":[]})"}) {
    std::ofstream(dir / "sweep.json") << text;
    try {
      ReadSweepPlanFile(dir.string());
      ADD_FAILURE() << "accepted " << text;
    } catch (const glio::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("sweep.json"), std::string::npos) << e.what();
    }
  }
}

TEST(SweepManifest, OneLinePerRunWithTheExactRunArguments) {
  const SweepPlan plan = QuickGridPlan();
  const std::string text = FormatManifest(plan, "/shared/sw/runs", 4);
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  EXPECT_EQ(line[0], '#');
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    ASSERT_TRUE(std::getline(in, line)) << "run " << i;
    std::string expected = std::to_string(i) + "\truns/" + plan.runs[i].name;
    for (const std::string& a :
         RunArguments(plan, plan.runs[i], "/shared/sw/runs/" + plan.runs[i].name, 4)) {
      expected += "\t" + a;
    }
    EXPECT_EQ(line, expected);
    EXPECT_NE(line.find("\t--threads\t4\t"), std::string::npos) << line;
  }
  EXPECT_FALSE(std::getline(in, line));
}

TEST(SweepManifest, ATabInAnArgumentIsRejected) {
  const SweepPlan plan = BuildSweepPlan("", {"world.name=a\tb"}, {ParseVary("world.rows=3")}, 1, 1);
  EXPECT_THROW(FormatManifest(plan, "/x", 1), glio::InputError);
}

TEST(SlurmArray, ConsecutiveIndicesBecomeRanges) {
  EXPECT_EQ(FormatArrayIndices({0, 1, 2, 3}), "0-3");
  EXPECT_EQ(FormatArrayIndices({0, 1, 2, 3, 5, 7, 8, 9}), "0-3,5,7-9");
  EXPECT_EQ(FormatArrayIndices({4}), "4");
  EXPECT_EQ(FormatArrayIndices({}), "");
}

TEST(SlurmBatchScript, CarriesEveryOptionAndTheArray) {
  SlurmOptions slurm;
  slurm.cpus_per_task = 2;
  slurm.max_parallel = 3;
  slurm.time = "00:05:00";
  slurm.mem = "1G";
  slurm.partition = "debug";
  slurm.account = "lab";
  slurm.qos = "short";
  slurm.sbatch_args = {"--exclusive"};
  const std::string s =
      FormatBatchScript("quick", "/shared/sw", "/opt/glio", "/home/u", slurm, {0, 1, 2, 5});
  for (const char* line :
       {"#!/bin/bash\n", "#SBATCH --array=0-2,5%3\n", "#SBATCH --cpus-per-task=2\n",
        "#SBATCH --time=00:05:00\n", "#SBATCH --mem=1G\n", "#SBATCH --partition=debug\n",
        "#SBATCH --account=lab\n", "#SBATCH --qos=short\n", "#SBATCH --exclusive\n",
        "#SBATCH --output=/shared/sw/slurm/logs/%A_%a.out\n", "#SBATCH --chdir=/home/u\n",
        "sweep='/shared/sw'\n", "glio='/opt/glio'\n"}) {
    EXPECT_NE(s.find(line), std::string::npos) << line;
  }
  // Options left empty are the cluster's defaults: no line.
  const std::string plain = FormatBatchScript("q", "/s", "/g", "/w", SlurmOptions(), {0});
  EXPECT_EQ(plain.find("--time"), std::string::npos);
  EXPECT_EQ(plain.find("--partition"), std::string::npos);
  EXPECT_NE(plain.find("#SBATCH --array=0\n"), std::string::npos);
}

TEST(SlurmStates, ParsesSqueueAndSacctLines) {
  const std::map<int, std::string> states = ParseTaskStates(
      "12_0|COMPLETED\n12_1|CANCELLED by 0\n12_[2-5%2]|PENDING\n12_6|TIMEOUT\n12_7.batch|X\n"
      "garbage\n");
  EXPECT_EQ(states.size(), 3u);
  EXPECT_EQ(states.at(0), "COMPLETED");
  EXPECT_EQ(states.at(1), "CANCELLED");
  EXPECT_EQ(states.at(6), "TIMEOUT");
  EXPECT_FALSE(RetryableState("CANCELLED"));
  for (const char* s : {"FAILED", "TIMEOUT", "PREEMPTED", "NODE_FAIL", "OUT_OF_MEMORY"}) {
    EXPECT_TRUE(RetryableState(s)) << s;
  }
}

}  // namespace
}  // namespace harness
