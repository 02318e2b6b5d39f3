// KITTI-style folder round trip and its documented file formats.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "datasets/dataset.h"
#include "tests/datasets/compare.h"
#include "tests/datasets/synthetic_log.h"

namespace {

using glio_test::WriteKitti;

TEST(DatasetKitti, RoundTripIsExact) {
  const datasets::SensorLog log = glio_test::SyntheticLog(1.0, 400, 21);
  const std::string dir = WriteKitti("kitti_roundtrip", log);
  // The KITTI file layout: 16 bytes per point, 6 bytes of side data per point.
  EXPECT_EQ(std::filesystem::file_size(dir + "/velodyne/000000.bin"), 400u * 16);
  EXPECT_EQ(std::filesystem::file_size(dir + "/velodyne_times/000000.bin"), 400u * 6);
  datasets::ReadReport report;
  const datasets::SensorLog back = datasets::ReadSensorLog(dir, {}, &report);
  glio_test::ExpectSameMessages(log.messages, back.messages);
  EXPECT_TRUE(report.warnings.empty());
  EXPECT_EQ(report.extrinsics_source, "calib.yaml");
  EXPECT_EQ(back.metadata.extrinsics.T_body_antenna.matrix(),
            log.metadata.extrinsics.T_body_antenna.matrix());
  ASSERT_EQ(back.truth.size(), log.truth.size());
  // poses.txt: first pose identity, one line per scan.
  std::ifstream poses(dir + "/poses.txt");
  double v[12];
  for (double& x : v) poses >> x;
  EXPECT_NEAR(v[0], 1.0, 1e-12);
  EXPECT_NEAR(v[3], 0.0, 1e-12);
  EXPECT_NEAR(v[5], 1.0, 1e-12);
  std::filesystem::remove_all(dir);
}

TEST(DatasetKitti, PosesTxtAloneGivesTruthAtScanStamps) {
  const datasets::SensorLog log = glio_test::SyntheticLog(0.5, 50, 22);
  const std::string dir = WriteKitti("kitti_poses", log);
  std::filesystem::remove(dir + "/ground_truth.tum");
  datasets::ReadReport report;
  const datasets::SensorLog back = datasets::ReadSensorLog(dir, {}, &report);
  EXPECT_EQ(report.truth_topic, "poses.txt");
  ASSERT_EQ(back.truth.size(), report.num_scans);
  // Relative motion between scans equals the truth's (world = body at the first scan).
  const Eigen::Isometry3d rel_truth =
      log.truth[0].T_world_body.inverse() * log.truth[10].T_world_body;  // t = 0 -> 0.1 s
  const Eigen::Isometry3d rel_back =
      back.truth[0].T_world_body.inverse() * back.truth[1].T_world_body;
  EXPECT_TRUE(rel_truth.isApprox(rel_back, 1e-9));
  std::filesystem::remove_all(dir);
}

TEST(DatasetKitti, BadCsvLineNamesFileAndLine) {
  const datasets::SensorLog log = glio_test::SyntheticLog(0.3, 20, 23);
  const std::string dir = WriteKitti("kitti_bad", log);
  std::ofstream(dir + "/imu.csv", std::ios::app) << "5.000000000,1,2,x,4,5,6\n";
  try {
    datasets::ReadSensorLog(dir, {});
    FAIL() << "expected a glio::InputError";
  } catch (const glio::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("imu.csv:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("az_mps2"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

// A times.txt line of vertical tab or form feed is blank (operator>> splits it into no cells); it
// used to end the reader with an uncaught std::out_of_range (found by tests/fuzz/fuzz_kitti).
TEST(DatasetKitti, WhitespaceOnlyTimesLineIsBlank) {
  const datasets::SensorLog log = glio_test::SyntheticLog(0.3, 20, 24);
  const std::string dir = WriteKitti("kitti_vtab", log);
  const datasets::SensorLog before = datasets::ReadSensorLog(dir, {});
  std::ifstream in(dir + "/times.txt");
  std::string first, rest, line;
  std::getline(in, first);
  while (std::getline(in, line)) rest += line + "\n";
  in.close();
  std::ofstream(dir + "/times.txt") << first << "\n\v\n \f\t\n" << rest;
  const datasets::SensorLog after = datasets::ReadSensorLog(dir, {});
  glio_test::ExpectSameMessages(before.messages, after.messages);
  std::filesystem::remove_all(dir);
}

// feed_order.csv counts are whole numbers >= 0: -5 was cast to size_t (undefined behaviour).
TEST(DatasetKitti, NegativeFeedOrderCountNamesFileAndLine) {
  const datasets::SensorLog log = glio_test::SyntheticLog(0.3, 20, 25);
  const std::string dir = WriteKitti("kitti_order", log);
  std::ofstream(dir + "/feed_order.csv") << "scan,imu_before,gnss_before\n0,-5.0,0\n";
  try {
    datasets::ReadSensorLog(dir, {});
    FAIL() << "expected a glio::InputError";
  } catch (const glio::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("feed_order.csv:2: column imu_before"), std::string::npos)
        << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
