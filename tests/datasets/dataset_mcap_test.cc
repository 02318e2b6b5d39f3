// ROS 2 MCAP round trips: written SensorLogs read back identical in every cloud layout and chunk
// compression, the same input gives the same bytes, and the official TypeScript reader
// (@mcap/core + @foxglove/rosmsg2-serialization, tests/mcap/read_glio_mcap.mjs) reads our files.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "datasets/dataset.h"
#include "datasets/dataset_mcap_records.h"
#include "tests/datasets/compare.h"
#include "tests/datasets/synthetic_log.h"

namespace {

using glio_test::Bytes;
using glio_test::ExpectSameMessages;
using glio_test::SyntheticLog;
using glio_test::TempPath;

datasets::WriteOptions Mcap(bool lz4 = false, bool zstd = false) {
  datasets::WriteOptions options;
  options.format = datasets::DatasetFormat::kMcap;
  options.lz4 = lz4;
  options.zstd = zstd;
  return options;
}

TEST(DatasetMcap, RoundTripIsExact) {
  const datasets::SensorLog log = SyntheticLog(1.0, 500, 7);
  const std::string path = TempPath("roundtrip.mcap");
  datasets::WriteDataset(path, log, Mcap());
  datasets::ReadReport report;
  const datasets::SensorLog back = datasets::ReadSensorLog(path, {}, &report);
  ExpectSameMessages(log.messages, back.messages);
  EXPECT_EQ(report.format, datasets::DatasetFormat::kMcap);
  EXPECT_EQ(report.lidar_topic, "/points");
  EXPECT_EQ(report.imu_topic, "/imu/data");
  EXPECT_EQ(report.gnss_topic, "/gnss/fix");
  EXPECT_EQ(report.truth_topic, "/ground_truth/odom");
  EXPECT_EQ(report.extrinsics_source, "/glio/metadata");
  EXPECT_EQ(report.point_time_convention,
            "field 'time' float32, relative to the scan stamp, seconds");
  EXPECT_TRUE(report.warnings.empty()) << report.warnings.front();
  EXPECT_EQ(report.exact_stamps, log.messages.size() + log.truth.size());
  EXPECT_EQ(back.metadata.lidar_model, "vlp16");
  glio_test::ExpectSameTruthAndMetadata(log, back);
  std::filesystem::remove(path);
}

TEST(DatasetMcap, EveryLayoutAndCompressionRoundTrips) {
  const datasets::SensorLog base = SyntheticLog(0.5, 300, 8);
  struct Case {
    datasets::CloudLayout layout;
    bool lz4, zstd;
    double tol_s;
  };
  std::uintmax_t plain_size = 0;
  for (const Case& c : {Case{datasets::CloudLayout::kVelodyne, false, false, 0.0},
                        Case{datasets::CloudLayout::kRobosense, false, false, 1e-6},
                        Case{datasets::CloudLayout::kOuster, false, false, 1e-9},
                        Case{datasets::CloudLayout::kVelodyne, true, false, 0.0},
                        Case{datasets::CloudLayout::kVelodyne, false, true, 0.0}}) {
    datasets::SensorLog log = base;
    log.metadata.cloud_layout = c.layout;
    const std::string path = TempPath("layout.mcap");
    datasets::WriteDataset(path, log, Mcap(c.lz4, c.zstd));
    SCOPED_TRACE(std::string(datasets::ToString(c.layout)) + (c.lz4 ? " lz4" : "") +
                 (c.zstd ? " zstd" : ""));
    const std::uintmax_t size = std::filesystem::file_size(path);
    if (!c.lz4 && !c.zstd && c.layout == datasets::CloudLayout::kVelodyne) plain_size = size;
    if (c.lz4 || c.zstd) {
      EXPECT_LT(size, plain_size);  // the chunks are compressed
    }
    datasets::ReadReport report;
    const datasets::SensorLog back = datasets::ReadSensorLog(path, {}, &report);
    ExpectSameMessages(log.messages, back.messages, c.tol_s);
    EXPECT_TRUE(report.warnings.empty()) << report.warnings.front();
    std::filesystem::remove(path);
  }
}

TEST(DatasetMcap, SameInputGivesByteIdenticalFiles) {
  const datasets::SensorLog log = SyntheticLog(0.5, 200, 9);
  for (const datasets::WriteOptions& options : {Mcap(), Mcap(false, true)}) {
    datasets::WriteDataset(TempPath("same_a.mcap"), log, options);
    datasets::WriteDataset(TempPath("same_b.mcap"), log, options);
    const std::string a = Bytes(TempPath("same_a.mcap"));
    EXPECT_GT(a.size(), 1000u);
    EXPECT_EQ(a, Bytes(TempPath("same_b.mcap")));
  }
  std::filesystem::remove(TempPath("same_a.mcap"));
  std::filesystem::remove(TempPath("same_b.mcap"));
}

std::uint64_t U64At(const std::string& bytes, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i)
    v |= std::uint64_t{static_cast<std::uint8_t>(bytes[at + i])} << (8 * i);
  return v;
}

TEST(DatasetMcap, Crc32OfTheStandardCheckValueAndCombinedCrcs) {
  namespace mcap = datasets::internal::mcap;
  const std::string check = "123456789";
  const auto* p = reinterpret_cast<const std::uint8_t*>(check.data());
  EXPECT_EQ(mcap::Crc32(0, p, check.size()), 0xCBF43926u);
  worlds::Rng rng(12);
  std::vector<std::uint8_t> data(5000);
  for (auto& b : data) b = static_cast<std::uint8_t>(rng.Uniform(0.0, 256.0));
  const std::uint32_t whole = mcap::Crc32(0, data.data(), data.size());
  for (std::size_t split :
       {std::size_t{0}, std::size_t{1}, std::size_t{7}, std::size_t{4096}, data.size()}) {
    const std::uint32_t a = mcap::Crc32(0, data.data(), split);
    const std::uint32_t b = mcap::Crc32(0, data.data() + split, data.size() - split);
    EXPECT_EQ(mcap::Crc32(a, data.data() + split, data.size() - split), whole) << split;
    EXPECT_EQ(mcap::Crc32Combine(a, b, data.size() - split), whole) << split;
  }
}

TEST(DatasetMcap, DataEndHoldsTheCrcOfTheDataSection) {
  for (const datasets::WriteOptions& options : {Mcap(), Mcap(true, false)}) {
    const std::string path = TempPath("data_crc.mcap");
    datasets::WriteDataset(path, SyntheticLog(0.5, 3000, 13), options);
    const std::string bytes = Bytes(path);
    // Footer: 9-byte record header, summary_start, summary_offset_start, summary_crc; magic.
    const std::size_t footer = bytes.size() - 8 - 9 - 20;
    const auto summary_start = static_cast<std::size_t>(U64At(bytes, footer + 9));
    const std::size_t data_end = summary_start - 13;  // Data End: opcode, length 4, crc
    ASSERT_EQ(bytes[data_end], 0x0F);
    ASSERT_EQ(U64At(bytes, data_end + 1), 4u);
    std::uint32_t stored = 0;
    std::memcpy(&stored, bytes.data() + data_end + 9, 4);
    EXPECT_EQ(stored, datasets::internal::mcap::Crc32(
                          0, reinterpret_cast<const std::uint8_t*>(bytes.data()), data_end));
    std::filesystem::remove(path);
  }
}

// The official reader's view of a file of ours: counts, schema names, a cloud, a fix.
void ExpectReadByMcapCore(const datasets::SensorLog& log, const std::string& path) {
  nlohmann::json expect;
  std::size_t scans = 0, imu = 0, gnss = 0;
  const fusion::PointCloud* cloud = nullptr;
  const fusion::GnssFix* fix = nullptr;
  for (const auto& m : log.messages) {
    if (const auto* c = std::get_if<fusion::PointCloud>(&m)) {
      if (scans++ == 0) cloud = c;
    } else if (const auto* g = std::get_if<fusion::GnssFix>(&m)) {
      if (gnss++ == 0) fix = g;
    } else {
      ++imu;
    }
  }
  ASSERT_TRUE(cloud != nullptr && fix != nullptr);
  const auto topic = [&](const char* name, const char* schema, std::size_t count) {
    expect["topics"][name] = {{"schema", schema}, {"count", count}};
  };
  topic("/points", "sensor_msgs/msg/PointCloud2", scans);
  topic("/imu/data", "sensor_msgs/msg/Imu", imu);
  topic("/gnss/fix", "sensor_msgs/msg/NavSatFix", gnss);
  topic("/ground_truth/odom", "nav_msgs/msg/Odometry", log.truth.size());
  topic("/tf_static", "tf2_msgs/msg/TFMessage", 1);
  topic("/glio/metadata", "std_msgs/msg/String", 1);
  topic("/glio/exact_stamps", "std_msgs/msg/Float64MultiArray", 4);
  expect["cloud_fields"] = nlohmann::json::parse(
      R"([["x",0,7,1],["y",4,7,1],["z",8,7,1],["intensity",12,7,1],["ring",16,4,1],)"
      R"(["time",20,7,1]])");
  expect["cloud_points"] = cloud->size();
  expect["cloud_x0"] = static_cast<double>(cloud->points_lidar[0].x());
  std::vector<double> covariance;
  for (int i = 0; i < 9; ++i) covariance.push_back(fix->position_cov_enu_m2(i / 3, i % 3));
  expect["fix"] = {
      {"latitude", fix->lat_deg}, {"longitude", fix->lon_deg},
      {"altitude", fix->alt_m},   {"status", -1},  // the synthetic log's first fix has no solution
      {"covariance", covariance}, {"satellites", fix->num_sats}};
  ASSERT_EQ(fix->status, fusion::GnssStatus::kNone);
  const std::string expect_path = path + ".expect.json";
  std::ofstream(expect_path) << expect.dump();
  const std::string cmd = "/usr/bin/node " + std::string(GLIO_SOURCE_DIR) +
                          "/tests/mcap/read_glio_mcap.mjs --modules " +
                          std::string(GLIO_NPM_MODULES) + " " + path + " " + expect_path;
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::filesystem::remove(expect_path);
}

TEST(DatasetMcap, ReadByTheOfficialTypeScriptReader) {
  const datasets::SensorLog log = SyntheticLog(1.0, 200, 10);
  for (const datasets::WriteOptions& options : {Mcap(), Mcap(true, false), Mcap(false, true)}) {
    const std::string path = TempPath("official.mcap");
    datasets::WriteDataset(path, log, options);
    ExpectReadByMcapCore(log, path);
    std::filesystem::remove(path);
  }
}

}  // namespace
