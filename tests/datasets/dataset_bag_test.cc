// ROS1 bag round trips: written SensorLogs read back identical, in every cloud layout, and
// readable by Debian's python3-rosbag.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "datasets/dataset.h"
#include "tests/datasets/compare.h"
#include "tests/datasets/synthetic_log.h"

namespace {

using glio_test::ExpectSameMessages;
using glio_test::SyntheticLog;
using glio_test::TempPath;

TEST(DatasetBag, RoundTripIsExact) {
  const datasets::SensorLog log = SyntheticLog(1.0, 500, 7);
  const std::string path = TempPath("roundtrip.bag");
  datasets::WriteDataset(path, log, {});
  datasets::ReadReport report;
  const datasets::SensorLog back = datasets::ReadSensorLog(path, {}, &report);
  ExpectSameMessages(log.messages, back.messages);
  EXPECT_EQ(report.lidar_topic, "/points");
  EXPECT_EQ(report.imu_topic, "/imu/data");
  EXPECT_EQ(report.gnss_topic, "/gnss/fix");
  EXPECT_EQ(report.extrinsics_source, "/glio/metadata");
  EXPECT_EQ(report.point_time_convention,
            "field 'time' float32, relative to the scan stamp, seconds");
  EXPECT_TRUE(report.warnings.empty()) << report.warnings.front();
  EXPECT_EQ(back.metadata.lidar_model, "vlp16");
  glio_test::ExpectSameTruthAndMetadata(log, back);
  std::filesystem::remove(path);
}

TEST(DatasetBag, RobosenseOusterAndLz4RoundTrip) {
  const datasets::SensorLog base = SyntheticLog(0.5, 300, 8);
  struct Case {
    datasets::CloudLayout layout;
    bool lz4;
    double tol_s;
    const char* convention;
  };
  for (const Case& c : {Case{datasets::CloudLayout::kRobosense, false, 1e-6,
                             "field 'timestamp' float64, absolute, seconds"},
                        Case{datasets::CloudLayout::kOuster, false, 1e-9,
                             "field 't' uint32, relative to the scan stamp, nanoseconds"},
                        Case{datasets::CloudLayout::kVelodyne, true, 0.0,
                             "field 'time' float32, relative to the scan stamp, seconds"}}) {
    datasets::SensorLog log = base;
    log.metadata.cloud_layout = c.layout;
    const std::string path = TempPath("layout.bag");
    datasets::WriteOptions options;
    options.lz4 = c.lz4;
    datasets::WriteDataset(path, log, options);
    datasets::ReadReport report;
    const datasets::SensorLog back = datasets::ReadSensorLog(path, {}, &report);
    SCOPED_TRACE(datasets::ToString(c.layout));
    ExpectSameMessages(log.messages, back.messages, c.tol_s);
    EXPECT_EQ(report.point_time_convention, c.convention);
    std::filesystem::remove(path);
  }
}

TEST(DatasetBag, StreamingWriterKeepsWriteOrderAtEqualStamps) {
  // Many messages at one publish time: record times are made strictly increasing.
  datasets::DatasetMetadata meta;
  const std::string path = TempPath("ties.bag");
  std::vector<feed::SensorMessage> written;
  {
    datasets::DatasetWriter writer(path, meta, {});
    worlds::Rng rng(3);
    for (int i = 0; i < 5; ++i) {
      fusion::PointCloud cloud = glio_test::SyntheticSweep(1.0 + i, 50, &rng);
      for (float& t : cloud.time_offset_s) t = 0.0f;  // arrival == stamp
      fusion::ImuSample imu;
      imu.t_s = 1.0 + i;
      fusion::GnssFix fix;
      fix.t_s = 1.0 + i;
      for (const feed::SensorMessage& m :
           {feed::SensorMessage(imu), feed::SensorMessage(fix), feed::SensorMessage(cloud)}) {
        writer.Write(m);
        written.push_back(m);
      }
    }
    writer.Close();
  }
  datasets::ReadReport report;
  const datasets::SensorLog back = datasets::ReadSensorLog(path, {}, &report);
  // Azimuth times are not needed: the zero time field is kept as is.
  EXPECT_EQ(report.scans_without_point_time, 0u);
  ExpectSameMessages(written, back.messages);
  std::filesystem::remove(path);
}

TEST(DatasetBag, ReadBackByPythonRosbag) {
  const datasets::SensorLog log = SyntheticLog(1.0, 200, 9);
  const std::string path = TempPath("python.bag");
  datasets::WriteDataset(path, log, {});
  std::size_t scans = 0, imu = 0, gnss = 0;
  for (const auto& m : log.messages) {
    scans += std::holds_alternative<fusion::PointCloud>(m);
    imu += std::holds_alternative<fusion::ImuSample>(m);
    gnss += std::holds_alternative<fusion::GnssFix>(m);
  }
  const std::string cmd =
      "/usr/bin/python3 " + std::string(GLIO_SOURCE_DIR) + "/tests/datasets/check_bag.py " + path +
      " --scans " + std::to_string(scans) + " --imu " + std::to_string(imu) + " --gnss " +
      std::to_string(gnss) + " --truth " + std::to_string(log.truth.size()) + " --points 200";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::filesystem::remove(path);
}

TEST(DatasetBag, QuantizeStampIsIdempotent) {
  worlds::Rng rng(11);
  for (int i = 0; i < 10000; ++i) {
    const double t = i < 5000 ? rng.Uniform(0.0, 3600.0) : rng.Uniform(1.6e9, 1.7e9);
    const double q = datasets::QuantizeStamp(t);
    ASSERT_EQ(datasets::QuantizeStamp(q), q) << "sample " << i;
    ASSERT_NEAR(q, t, 0.6e-9 * std::max(1.0, t / 1e6)) << "sample " << i;
  }
}

}  // namespace
