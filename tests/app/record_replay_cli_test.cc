// glio record / glio replay as a user runs them: a short recording replayed into a run folder,
// and bad input answered with exit code 2 and a message naming the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "reports/report_json.h"
#include "tests/app/glio_process.h"

namespace {

using app_test::Bytes;
using app_test::kTinyRun;
using app_test::RunGlio;
using app_test::ScratchDir;

TEST(RecordReplayCli, RecordThenReplayWritesARunFolder) {
  const auto dir = ScratchDir("record_replay_cli");
  const std::string bag = (dir / "tiny.bag").string();
  const auto rec = RunGlio("record scenarios/quick.yaml --out '" + bag + "'" + kTinyRun);
  ASSERT_EQ(rec.exit_code, 0) << rec.output;
  EXPECT_NE(rec.output.find("45 scans"), std::string::npos) << rec.output;
  const std::string out = (dir / "run").string();
  const auto rep = RunGlio("replay '" + bag + "' --out '" + out + "' --quiet");
  ASSERT_EQ(rep.exit_code, 0) << rep.output;
  for (const char* file : {"report.json", "est.tum", "gt.tum", "errors.csv", "replay.json"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / "run" / file)) << file;
  }
  const reports::RunReport report = reports::ReadRunReport(out + "/report.json");
  EXPECT_EQ(report.schema, reports::kReportSchema);
  ASSERT_EQ(report.runs.size(), 1u);
  EXPECT_GT(report.runs[0].second.matched_poses, 3);
  // --gt in KITTI format has one pose per scan: a TUM truth file is accepted, a 2-line KITTI
  // file for 45 scans is not.
  const auto gt =
      RunGlio("replay '" + bag + "' --out '" + out + "' --quiet --gt '" + out + "/gt.tum'");
  EXPECT_EQ(gt.exit_code, 0) << gt.output;
  app_test::WriteText(dir / "short.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1 0\n");
  const auto bad_gt = RunGlio("replay '" + bag + "' --out '" + out + "' --quiet --gt '" +
                              (dir / "short.txt").string() + "'");
  EXPECT_EQ(bad_gt.exit_code, 2) << bad_gt.output;
  EXPECT_NE(bad_gt.output.find("short.txt"), std::string::npos) << bad_gt.output;
}

// `glio run --sim-only` is the short form of `glio record --format kitti`: the very same folder,
// file for file and byte for byte, which `glio replay` reads.
TEST(RecordReplayCli, SimOnlyWritesTheKittiFolderOfRecord) {
  namespace fs = std::filesystem;
  const auto dir = ScratchDir("record_replay_cli_sim_only");
  const fs::path sim_only = dir / "sim_only";
  const fs::path kitti = dir / "kitti";
  const auto run =
      RunGlio("run scenarios/quick.yaml --sim-only --out '" + sim_only.string() + "'" + kTinyRun);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto rec = RunGlio("record scenarios/quick.yaml --format kitti --out '" + kitti.string() +
                           "'" + kTinyRun);
  ASSERT_EQ(rec.exit_code, 0) << rec.output;
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(kitti)) {
    if (!entry.is_regular_file()) continue;
    const fs::path relative = entry.path().lexically_relative(kitti);
    ASSERT_TRUE(fs::exists(sim_only / relative)) << relative;
    EXPECT_EQ(Bytes(sim_only / relative), Bytes(entry.path())) << relative;
    ++files;
  }
  EXPECT_GT(files, 45);  // 45 scans in velodyne/ and velodyne_times/, the text files
  EXPECT_FALSE(fs::exists(sim_only / "scans"));
  const auto rep =
      RunGlio("replay '" + sim_only.string() + "' --out '" + (dir / "run").string() + "' --quiet");
  EXPECT_EQ(rep.exit_code, 0) << rep.output;
}

TEST(RecordReplayCli, BadInputExitsWithTwo) {
  const auto dir = ScratchDir("record_replay_cli_bad");
  const auto missing = RunGlio("replay '" + (dir / "none.bag").string() + "' --quiet");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("none.bag"), std::string::npos) << missing.output;
  app_test::WriteText(dir / "junk.bag", "#ROSBAG V2.0\nnot a bag");
  const auto junk = RunGlio("replay '" + (dir / "junk.bag").string() + "' --quiet");
  EXPECT_EQ(junk.exit_code, 2) << junk.output;
  // The bag structure check names the byte (datasets/dataset_bag_check.cc).
  EXPECT_NE(junk.output.find("junk.bag: the record at byte 13 has a header length past the end"),
            std::string::npos)
      << junk.output;
  // An impossible --truth-origin is refused before the dataset is read.
  const auto origin =
      RunGlio("replay '" + (dir / "none.bag").string() + "' --truth-origin 95,16,180 --quiet");
  EXPECT_EQ(origin.exit_code, 2) << origin.output;
  EXPECT_NE(origin.output.find("--truth-origin: truth_origin [95, 16, 180]: expected a latitude"),
            std::string::npos)
      << origin.output;
  const auto no_dir = RunGlio("record scenarios/quick.yaml --out '" +
                              (dir / "no" / "such" / "x.bag").string() + "'" + kTinyRun);
  EXPECT_EQ(no_dir.exit_code, 2) << no_dir.output;
  const auto format = RunGlio("record scenarios/quick.yaml --out x --format zip");
  EXPECT_EQ(format.exit_code, 2) << format.output;
}

}  // namespace
