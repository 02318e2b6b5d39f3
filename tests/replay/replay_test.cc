// glio replay without the simulator: this test links glio_replay only (no MuJoCo, Embree or
// OSMesa). A synthetic recording written as a KITTI-style folder is read back and fed to the core
// in its order; the --gt readers take TUM and KITTI files; the presets are found by name.
#include "replay/replay.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/input_error.h"
#include "tests/datasets/compare.h"
#include "tests/datasets/synthetic_log.h"

namespace {

namespace fs = std::filesystem;

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

TEST(Replay, FeedsEveryMessageOfTheRecordingToTheCore) {
  const datasets::SensorLog log = glio_test::SyntheticLog(2.0, 600, 3);
  const std::string dataset = glio_test::TempPath("replay_synthetic_kitti");
  fs::remove_all(dataset);
  datasets::WriteOptions write;
  write.format = datasets::DatasetFormat::kKitti;
  datasets::WriteDataset(dataset, log, write);

  replay::ReplayOptions options;
  options.dataset = dataset;
  const replay::ReplayResult result = replay::RunReplay(options, fusion::Config{});
  std::size_t scans = 0, imu = 0, gnss = 0;
  for (const feed::SensorMessage& m : log.messages) {
    scans += std::holds_alternative<fusion::PointCloud>(m) ? 1 : 0;
    imu += std::holds_alternative<fusion::ImuSample>(m) ? 1 : 0;
    gnss += std::holds_alternative<fusion::GnssFix>(m) ? 1 : 0;
  }
  EXPECT_EQ(result.read.num_scans, scans);
  EXPECT_EQ(result.read.num_imu, imu);
  EXPECT_EQ(result.read.num_gnss, gnss);
  EXPECT_EQ(result.scan_stamps_s.size(), scans);
  EXPECT_EQ(result.gnss.size(), gnss);
  EXPECT_EQ(result.scan_ms.size(), result.records.size());
  EXPECT_EQ(result.truth.size(), log.truth.size());
  EXPECT_GT(result.data_s, 1.5);
  fs::remove_all(dataset);
}

TEST(Replay, ReadsTumAndKittiGroundTruth) {
  const std::string tum = glio_test::TempPath("replay_gt.tum");
  WriteText(tum, "# t x y z qx qy qz qw\n0.5 1 2 3 0 0 0 1\n0.6 1.5 2 3 0 0 0 1\n");
  const reports::Trajectory from_tum =
      replay::ReadGroundTruthFile(tum, {}, Eigen::Isometry3d::Identity());
  ASSERT_EQ(from_tum.size(), 2u);
  EXPECT_EQ(from_tum.t_s[1], 0.6);
  EXPECT_EQ(from_tum.position_m[1].x(), 1.5);

  // KITTI: T_lidar0_lidar per scan, turned into body poses with T_body_lidar.
  const std::string kitti = glio_test::TempPath("replay_gt_kitti.txt");
  WriteText(kitti, "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 2 0 1 0 0 0 0 1 0\n");
  Eigen::Isometry3d T_body_lidar = Eigen::Isometry3d::Identity();
  T_body_lidar.translation() = Eigen::Vector3d(0.0, 0.0, 1.0);
  const reports::Trajectory from_kitti =
      replay::ReadGroundTruthFile(kitti, {10.0, 10.1}, T_body_lidar);
  ASSERT_EQ(from_kitti.size(), 2u);
  EXPECT_EQ(from_kitti.t_s[1], 10.1);
  EXPECT_TRUE(from_kitti.position_m[1].isApprox(Eigen::Vector3d(2.0, 0.0, 0.0)));
  // One pose per scan: a KITTI file with more or fewer poses than scans is bad input.
  EXPECT_THROW(replay::ReadGroundTruthFile(kitti, {10.0}, T_body_lidar), glio::InputError);
  EXPECT_THROW(replay::ReadGroundTruthFile(kitti, {10.0, 10.1, 10.2}, T_body_lidar),
               glio::InputError);
  WriteText(kitti, "1 2 3\n");
  EXPECT_THROW(replay::ReadGroundTruthFile(kitti, {10.0}, T_body_lidar), glio::InputError);
  fs::remove(tum);
  fs::remove(kitti);
}

TEST(Replay, FindsThePresetsByName) {
  replay::DatasetPreset preset{};
  for (const char* name : {"nclt", "urbannav", "m2dgr", "orchard"}) {
    EXPECT_TRUE(replay::FindDatasetPreset(name, &preset)) << name;
    EXPECT_STREQ(preset.name, name);
  }
  EXPECT_FALSE(replay::FindDatasetPreset("kitti", &preset));
}

}  // namespace
