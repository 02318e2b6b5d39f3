// glio record --format mcap and glio replay of MCAP files as a user runs them: a ROS 2 MCAP
// written by the official TypeScript writer (@mcap/core + @foxglove/rosmsg2-serialization,
// tests/mcap/write_ros2_mcap.mjs) replays into a run folder; corrupt MCAP files exit 2 with one
// line naming the file, the offset or record and what was expected.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "tests/app/glio_process.h"

namespace {

using app_test::Bytes;
using app_test::RunGlio;
using app_test::ScratchDir;

// The MCAP of the TypeScript writer (a robot standing in a room for 4 s).
std::filesystem::path WriteByMcapCore(const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / "ros2.mcap";
  const std::string cmd = "/usr/bin/node '" + std::string(GLIO_SOURCE_DIR) +
                          "/tests/mcap/write_ros2_mcap.mjs' --modules '" +
                          std::string(GLIO_NPM_MODULES) + "' '" + path.string() + "' > /dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return path;
}

TEST(McapCli, AnMcapOfTheTypeScriptWriterReplays) {
  const auto dir = ScratchDir("mcap_cli_ros2");
  const std::filesystem::path mcap = WriteByMcapCore(dir);
  const auto rep =
      RunGlio("replay '" + mcap.string() + "' --out '" + (dir / "run").string() + "' --quiet");
  ASSERT_EQ(rep.exit_code, 0) << rep.output;
  std::ifstream in(dir / "run" / "replay.json");
  const nlohmann::json replay = nlohmann::json::parse(in);
  const nlohmann::json& input = replay.at("input");
  EXPECT_EQ(input.at("format"), "mcap");
  EXPECT_EQ(input.at("lidar_topic"), "/velodyne_points");
  EXPECT_EQ(input.at("imu_topic"), "/imu");
  EXPECT_EQ(input.at("gnss_topic"), "/fix");
  EXPECT_EQ(input.at("extrinsics"), "/tf_static");
  EXPECT_EQ(input.at("point_time"), "field 'time' float32, relative to the scan stamp, seconds");
  EXPECT_EQ(input.at("scans"), 40);
  EXPECT_EQ(input.at("imu"), 801);
  EXPECT_EQ(input.at("gnss"), 20);
  EXPECT_TRUE(input.at("warnings").empty()) << input.at("warnings");
  EXPECT_GT(Bytes(dir / "run" / "est.tum").size(), 100u);
}

TEST(McapCli, RecordWritesAnMcapThatReplays) {
  const auto dir = ScratchDir("mcap_cli_record");
  const std::string mcap = (dir / "tiny.mcap").string();
  const auto rec = RunGlio("record scenarios/quick.yaml --format mcap --zstd --out '" + mcap +
                           "' --set duration_s=4.5 --set world.rows=2 "
                           "--set world.row_length_m=10 --quiet");
  ASSERT_EQ(rec.exit_code, 0) << rec.output;
  EXPECT_NE(rec.output.find("45 scans"), std::string::npos) << rec.output;
  EXPECT_EQ(Bytes(mcap).substr(0, 5), "\x89MCAP");
  const auto rep = RunGlio("replay '" + mcap + "' --out '" + (dir / "run").string() + "' --quiet");
  ASSERT_EQ(rep.exit_code, 0) << rep.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "run" / "gt.tum"));
  const auto bag_zstd = RunGlio("record scenarios/quick.yaml --zstd --out x.bag --quiet");
  EXPECT_EQ(bag_zstd.exit_code, 2) << bag_zstd.output;
  EXPECT_NE(bag_zstd.output.find("--zstd"), std::string::npos) << bag_zstd.output;
}

TEST(McapCli, CorruptMcapIsBadInputWithOneLine) {
  const auto dir = ScratchDir("mcap_cli_bad");
  const std::string good = Bytes(WriteByMcapCore(dir));
  ASSERT_GT(good.size(), 100000u);
  struct Case {
    const char* name;
    std::string bytes;
    const char* expected;
  };
  std::string bad_magic = good, bad_crc = good;
  bad_magic[3] = 'X';
  bad_crc[good.size() / 2] = static_cast<char>(bad_crc[good.size() / 2] ^ 0x40);
  for (const Case& c : {Case{"magic.mcap", bad_magic, "offset 0: bad magic: expected 89 4D 43"},
                        Case{"cut.mcap", good.substr(0, good.size() / 2), "no closing magic"},
                        Case{"tiny.mcap", good.substr(0, 20), "truncated: 20 bytes"},
                        Case{"crc.mcap", bad_crc, "Chunk record: CRC 0x"}}) {
    const std::filesystem::path path = dir / c.name;
    app_test::WriteText(path, c.bytes);
    const auto result =
        RunGlio("replay '" + path.string() + "' --quiet --out '" + (dir / "run").string() + "'");
    EXPECT_EQ(result.exit_code, 2) << c.name << ": " << result.output;
    EXPECT_EQ(std::count(result.output.begin(), result.output.end(), '\n'), 1) << result.output;
    EXPECT_EQ(result.output.rfind("error: " + path.string() + ": ", 0), 0u) << result.output;
    EXPECT_NE(result.output.find(c.expected), std::string::npos) << c.name << ": " << result.output;
  }
}

}  // namespace
