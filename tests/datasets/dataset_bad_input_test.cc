// Bad dataset input: unusable data -> glio::InputError with a clear message; repairable data ->
// counted warnings; never a crash.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "datasets/dataset.h"
#include "datasets/dataset_point_time.h"
#include "tests/datasets/compare.h"
#include "tests/datasets/synthetic_log.h"

namespace {

using glio_test::ReadError;
using glio_test::TempPath;

TEST(DatasetBadInput, TruncatedBagIsAnError) {
  const datasets::SensorLog log = glio_test::SyntheticLog(0.5, 200, 31);
  const std::string path = TempPath("truncated.bag");
  datasets::WriteDataset(path, log, {});
  const auto size = std::filesystem::file_size(path);
  for (double keep : {0.9, 0.5, 0.1}) {
    std::filesystem::resize_file(path,
                                 static_cast<std::uintmax_t>(static_cast<double>(size) * keep));
    const std::string error = ReadError(path);
    EXPECT_NE(error.find("truncated"), std::string::npos) << keep << ": " << error;
    EXPECT_NE(error.find(path), std::string::npos) << error;
  }
  std::filesystem::remove(path);
  EXPECT_NE(ReadError(path).find("no such file"), std::string::npos);
}

TEST(DatasetBadInput, BagWithoutLidarTopicIsAnError) {
  datasets::SensorLog log = glio_test::SyntheticLog(0.3, 10, 32);
  log.messages.erase(std::remove_if(log.messages.begin(), log.messages.end(),
                                    [](const feed::SensorMessage& m) {
                                      return std::holds_alternative<fusion::PointCloud>(m);
                                    }),
                     log.messages.end());
  const std::string path = TempPath("nolidar.bag");
  datasets::WriteDataset(path, log, {});
  EXPECT_NE(ReadError(path).find("no LiDAR topic"), std::string::npos) << ReadError(path);
  std::filesystem::remove(path);
}

TEST(DatasetBadInput, CloudWithoutPointTimeFallsBackToAzimuth) {
  datasets::SensorLog log = glio_test::SyntheticLog(0.5, 720, 33);
  log.metadata.cloud_layout = datasets::CloudLayout::kXyzi;
  const std::string path = TempPath("notime.bag");
  datasets::WriteDataset(path, log, {});
  datasets::ReadReport report;
  const datasets::SensorLog back = datasets::ReadSensorLog(path, {}, &report);
  EXPECT_EQ(report.scans_without_point_time, report.num_scans);
  EXPECT_EQ(report.scans_without_ring, report.num_scans);
  ASSERT_FALSE(report.warnings.empty());
  EXPECT_NE(report.point_time_convention.find("azimuth"), std::string::npos);
  // The synthetic sweep turns clockwise at the sweep rate: azimuth times match the true ones.
  std::size_t i_true = 0;
  for (const auto& m : back.messages) {
    const auto* c = std::get_if<fusion::PointCloud>(&m);
    if (c == nullptr) continue;
    while (!std::holds_alternative<fusion::PointCloud>(log.messages[i_true])) ++i_true;
    const auto& truth = std::get<fusion::PointCloud>(log.messages[i_true++]);
    for (std::size_t k = 0; k < c->size(); ++k) {
      ASSERT_NEAR(c->time_offset_s[k], truth.time_offset_s[k], 1e-5) << "point " << k;
    }
  }
  std::filesystem::remove(path);
}

TEST(DatasetBadInput, NonMonotonicStampsAndNanPointsAreDroppedAndCounted) {
  datasets::SensorLog log = glio_test::SyntheticLog(1.0, 100, 34);
  int scan = 0, imu = 0;
  std::size_t nan_points = 0;
  for (auto& m : log.messages) {
    if (auto* c = std::get_if<fusion::PointCloud>(&m)) {
      if (++scan == 5) c->t_start_s -= 0.25;  // goes back in time: dropped
      c->points_lidar[3].x() = std::nanf("");
      c->points_lidar[7].z() = INFINITY;
      nan_points += 2;
    } else if (auto* s = std::get_if<fusion::ImuSample>(&m)) {
      if (++imu == 50) s->t_s -= 0.1;  // dropped
    }
  }
  const std::string path = TempPath("nonmono.bag");
  datasets::WriteDataset(path, log, {});
  datasets::ReadReport report;
  const datasets::SensorLog back = datasets::ReadSensorLog(path, {}, &report);
  EXPECT_EQ(report.non_monotonic_dropped, 2u);
  EXPECT_EQ(report.nan_points_dropped, nan_points - 2);  // the dropped scan's two are not seen
  EXPECT_EQ(back.messages.size(), log.messages.size() - 2);
  for (const auto& m : back.messages) {
    if (const auto* c = std::get_if<fusion::PointCloud>(&m)) {
      EXPECT_EQ(c->size(), 98u);
      for (const auto& p : c->points_lidar) ASSERT_TRUE(p.allFinite());
    }
  }
  EXPECT_GE(report.warnings.size(), 2u);
  std::filesystem::remove(path);
}

TEST(DatasetPointTime, DetectsTheDriverConventions) {
  const double stamp = 1.7e9 + 0.123456789;
  struct Case {
    std::uint8_t type;
    double lo, hi;
    bool absolute;
    double scale;
  };
  for (const Case& c : {Case{7, 0.0, 0.0999, false, 1.0},           // Velodyne
                        Case{7, -0.0999, 0.0, false, 1.0},          // stamp at the sweep end
                        Case{8, stamp, stamp + 0.0999, true, 1.0},  // RoboSense
                        Case{6, 0.0, 99.9e6, false, 1e-9},          // Ouster
                        Case{6, 0.0, 99.9e3, false, 1e-6},          // microseconds
                        Case{8, stamp * 1e9, stamp * 1e9 + 99.9e6, true, 1e-9}}) {  // Livox ns
    const auto d = datasets::DetectPointTime("t", c.type, c.lo, c.hi, stamp, 0.1);
    ASSERT_TRUE(d.has_value()) << int(c.type) << " " << c.hi;
    EXPECT_EQ(d->absolute, c.absolute) << d->Describe();
    EXPECT_EQ(d->scale_s, c.scale) << d->Describe();
  }
  EXPECT_FALSE(datasets::DetectPointTime("t", 8, 0.0, 5e12, stamp, 0.1).has_value());
}

}  // namespace
