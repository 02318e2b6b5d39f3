// Tests the glio CLI as a hostile or careless user drives it: every error is one line (escaped),
// a scenario name is never a path, a second YAML document is refused, --out naming a file is
// bad input, glio eval refuses overflowing coordinates, glio record onto a full disk exits 1
// with no partial bag, glio replay refuses a FIFO scan (instead of blocking) and never exits 0
// without an estimate.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include "tests/app/glio_process.h"

namespace {

namespace fs = std::filesystem;
using app_test::CountLines;
using app_test::kTinyRun;
using app_test::RunGlio;
using app_test::ScratchDir;

// Runs a shell command line from the source directory (for ulimit, trap and timeout).
app_test::ProcessResult RunShell(const std::string& line) {
  return app_test::RunCommand("cd '" + std::string(GLIO_SOURCE_DIR) + "' && bash -c \"" + line +
                              "\" 2>&1");
}

TEST(HostileInput, EchoedNewlinesStayOnOneLine) {
  const auto result = RunGlio("run --print-config --set \"$(printf 'world.rows\\nX=1\\ny')\"");
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_EQ(CountLines(result.output), 1) << result.output;
  EXPECT_NE(result.output.find("\\n"), std::string::npos) << result.output;
}

TEST(HostileInput, ScenarioNameIsNeverAPath) {
  const fs::path dir = ScratchDir("hostile_name");
  app_test::WriteText(dir / "escape.yaml", "name: \"../../escape\"\n");
  const auto result = RunGlio("run '" + (dir / "escape.yaml").string() + "' --quiet");
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("escape.yaml:1: name must be a name"), std::string::npos)
      << result.output;
  const auto dots = RunGlio("run --print-config --set name=..");
  EXPECT_EQ(dots.exit_code, 2) << dots.output;
  EXPECT_EQ(CountLines(dots.output), 1) << dots.output;
}

TEST(HostileInput, SecondYamlDocumentIsRefused) {
  const fs::path dir = ScratchDir("hostile_documents");
  app_test::WriteText(dir / "two.yaml", "seed: 3\n---\nworld: {rows: 99999}\n");
  const auto result = RunGlio("run '" + (dir / "two.yaml").string() + "' --print-config");
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("two.yaml:2: a scenario is one YAML document"), std::string::npos)
      << result.output;
}

TEST(HostileInput, OutNamingAFileIsBadInput) {
  const fs::path dir = ScratchDir("hostile_out_file");
  app_test::WriteText(dir / "file", "x");
  const auto result =
      RunGlio("run --out '" + (dir / "file").string() + "'" + std::string(kTinyRun));
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("exists and is not a folder"), std::string::npos) << result.output;
  EXPECT_EQ(CountLines(result.output), 1) << result.output;
}

TEST(HostileInput, EvalRefusesOverflowingCoordinates) {
  const fs::path dir = ScratchDir("hostile_eval");
  std::string gt, est;
  for (int i = 0; i < 10; ++i) {
    gt += std::to_string(i) + " " + std::to_string(i) + " 0 0 0 0 0 1\n";
    est += std::to_string(i) + (i == 5 ? " 1e308" : " " + std::to_string(i)) + " 0 0 0 0 0 1\n";
  }
  app_test::WriteText(dir / "gt.tum", gt);
  app_test::WriteText(dir / "est.tum", est);
  const auto result =
      RunGlio("eval '" + (dir / "gt.tum").string() + "' '" + (dir / "est.tum").string() + "'");
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("est.tum:6: column 2"), std::string::npos) << result.output;
  EXPECT_EQ(result.output.find("nan"), std::string::npos) << result.output;
  EXPECT_EQ(result.output.find("inf"), std::string::npos) << result.output;
}

TEST(HostileInput, RecordOntoAFullDiskExitsOneWithoutAPartialBag) {
  const fs::path dir = ScratchDir("hostile_full_disk");
  const std::string bag = (dir / "full.bag").string();
  // A 256 KiB file-size limit fails the writes like a full disk (SIGXFSZ ignored: EFBIG).
  const auto limited = RunShell("trap '' XFSZ; ulimit -f 256; '" + app_test::GlioPath() +
                                "' record scenarios/quick.yaml --out '" + bag + "'" + kTinyRun);
  EXPECT_EQ(limited.exit_code, 1) << limited.output;
  EXPECT_NE(limited.output.find("full.bag: write failed"), std::string::npos) << limited.output;
  EXPECT_EQ(CountLines(limited.output), 1) << limited.output;
  EXPECT_FALSE(fs::exists(bag)) << "partial bag left behind";
}

TEST(HostileInput, ReplayRefusesAFifoScanAndNeverExitsZeroWithoutAnEstimate) {
  const fs::path dir = ScratchDir("hostile_replay");
  const std::string kitti = (dir / "kitti").string();
  const auto rec =
      RunGlio("record scenarios/quick.yaml --format kitti --out '" + kitti + "'" + kTinyRun);
  ASSERT_EQ(rec.exit_code, 0) << rec.output;
  // No usable IMU: every sample far beyond any IMU's range. Dropped, counted, and exit 1.
  {
    const fs::path copy = dir / "no_imu";
    fs::copy(kitti, copy, fs::copy_options::recursive);
    app_test::WriteText(copy / "imu.csv",
                        "t_s,ax_mps2,ay_mps2,az_mps2,gx_radps,gy_radps,gz_radps\n"
                        "0.1,1e6,0,0,0,0,0\n0.2,1e6,0,0,0,0,0\n");
    const auto rep = RunGlio("replay '" + copy.string() + "' --quiet --out '" +
                             (dir / "no_imu_out").string() + "'");
    EXPECT_EQ(rep.exit_code, 1) << rep.output;
    EXPECT_NE(rep.output.find("produced no estimate"), std::string::npos) << rep.output;
    EXPECT_EQ(rep.output.find("no ground truth"), std::string::npos) << rep.output;
    EXPECT_NE(rep.output.find("dropped 2 IMU samples"), std::string::npos) << rep.output;
  }
  // A FIFO in place of a scan file: refused with exit 2 (it blocked forever before; `timeout`
  // turns a regression into a failure instead of a hang).
  const fs::path scan = fs::path(kitti) / "velodyne" / "000003.bin";
  fs::remove(scan);
  ASSERT_EQ(mkfifo(scan.c_str(), 0600), 0);
  const auto timed = RunShell("timeout 30 '" + app_test::GlioPath() + "' replay '" + kitti +
                              "' --quiet --out '" + (dir / "out").string() + "'");
  EXPECT_EQ(timed.exit_code, 2) << timed.output;
  EXPECT_NE(timed.output.find("000003.bin: not a regular file"), std::string::npos) << timed.output;
}

}  // namespace
