// Tests harness/sweep's plan: every grid point gets its own run folder (values differing only in
// characters a file name cannot keep, such as "+5" and "-5", no longer share one), a collision or
// an over-long name is rejected before any run starts.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "common/input_error.h"
#include "harness/sweep.h"

namespace harness {
namespace {

SweepPlan Plan(const std::string& spec, int seeds = 1) {
  return BuildSweepPlan("", {}, {ParseVary(spec)}, seeds, 1);
}

TEST(SweepPlan, SignsAndPunctuationGiveDistinctFolders) {
  const SweepPlan plan = Plan("world.terrain.slope_pct=+5,-5,5, 5,5%2B,a/b,a-b", 2);
  ASSERT_EQ(plan.runs.size(), 14u);
  std::set<std::string> names;
  for (const SweepRun& run : plan.runs) {
    EXPECT_TRUE(names.insert(run.name).second) << run.name;
    EXPECT_EQ(run.name.find('/'), std::string::npos) << run.name;
    EXPECT_NE(run.name, "..");
  }
}

TEST(SweepPlan, ReadableNamesStayReadable) {
  const SweepPlan plan = Plan("gnss.outages.0.duration_s=30,60");
  EXPECT_EQ(plan.runs[0].name, "gnss.outages.0.duration_s=30__seed-1");
  EXPECT_EQ(plan.runs[1].name, "gnss.outages.0.duration_s=60__seed-1");
}

TEST(SweepPlan, CollidingGridPointsAreRejectedBeforeAnyRun) {
  // "x__b=1" on the first axis with "1" on the second renders like "x" with "1__b=1": the same
  // folder. The plan refuses it instead of letting two runs share a folder.
  SweepAxis a{"a", {"x__b=1", "x"}};
  SweepAxis b{"b", {"1", "1__b=1"}};
  EXPECT_THROW(BuildSweepPlan("", {}, {a, b}, 1, 1), glio::InputError);
}

TEST(SweepPlan, AVariedSeedIsRejected) {
  // Each run's --seed overrides the scenario's seed key: "--vary seed=2,3" would run the first
  // seed under every name. --seeds varies it.
  EXPECT_THROW(Plan("seed=2,3"), glio::InputError);
  const SweepPlan plan = Plan("world.rows=3,4", 2);
  ASSERT_EQ(plan.runs.size(), 4u);
  EXPECT_EQ(plan.runs[1].seed, 2u);
}

TEST(SweepPlan, WithoutAxesItRunsTheScenarioOverItsSeeds) {
  const SweepPlan plan = BuildSweepPlan("", {}, {}, 3, 6);
  ASSERT_EQ(plan.runs.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(plan.runs[k].seed, 6u + k);
    EXPECT_EQ(plan.runs[k].name, "seed-" + std::to_string(6 + k));
    EXPECT_TRUE(plan.runs[k].sets.empty());
  }
}

TEST(SweepPlan, OverlongFolderNameIsRejected) {
  EXPECT_THROW(Plan("world.rows=" + std::string(300, '1')), glio::InputError);
}

}  // namespace
}  // namespace harness
