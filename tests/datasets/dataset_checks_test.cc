// Tests datasets/dataset_checks and the readers' use of it: physically impossible recorded data
// (far beyond any sensor's range, non-finite, a non-rotation, a latitude of 95 deg) is dropped
// and counted or rejects the dataset naming file, line and field; times.txt lines are data, not
// headers; a FIFO in place of a scan file is refused instead of blocking.
#include "datasets/dataset_checks.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "datasets/dataset.h"
#include "tests/datasets/compare.h"
#include "tests/datasets/synthetic_log.h"

namespace {

namespace fs = std::filesystem;
using glio_test::TempPath;
using glio_test::WriteKitti;

std::string ErrorOf(const std::string& path, datasets::ReadReport* report = nullptr) {
  try {
    datasets::ReadSensorLog(path, {}, report);
  } catch (const glio::InputError& e) {
    return e.what();
  }
  return "";
}

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::trunc) << text;
}

// Replaces line `index` (0-based) of a file.
void ReplaceLine(const fs::path& path, int index, const std::string& line) {
  std::istringstream in(ReadText(path));
  std::string out, l;
  for (int i = 0; std::getline(in, l); ++i) out += (i == index ? line : l) + "\n";
  WriteText(path, out);
}

std::string LineOf(const fs::path& path, int index) {
  std::istringstream in(ReadText(path));
  std::string l;
  for (int i = 0; std::getline(in, l); ++i) {
    if (i == index) return l;
  }
  return "";
}

TEST(DatasetChecks, BoundsRejectOnlyTheImpossible) {
  fusion::ImuSample s;
  s.accel_mps2 = {0.0, 0.0, 9.81};
  EXPECT_EQ(datasets::ImpossibleImu(s), "");
  s.accel_mps2.x() = 16.0 * 9.81;  // a saturated +-16 g sensor: real data
  EXPECT_EQ(datasets::ImpossibleImu(s), "");
  s.accel_mps2.x() = 1e6;
  EXPECT_NE(datasets::ImpossibleImu(s).find("accel"), std::string::npos);
  s.accel_mps2.x() = 0.0;
  s.gyro_radps.z() = std::nan("");
  EXPECT_NE(datasets::ImpossibleImu(s).find("gyro"), std::string::npos);

  fusion::GnssFix f;
  f.status = fusion::GnssStatus::kFixed;
  f.lat_deg = 34.0;
  f.num_sats = 12;
  EXPECT_EQ(datasets::ImpossibleGnss(f), "");
  f.lat_deg = 95.0;
  EXPECT_NE(datasets::ImpossibleGnss(f).find("latitude"), std::string::npos);
  f.lat_deg = 34.0;
  f.position_cov_enu_m2(1, 1) = -1.0;
  EXPECT_NE(datasets::ImpossibleGnss(f).find("covariance"), std::string::npos);
  f.position_cov_enu_m2(1, 1) = std::nan("");
  EXPECT_NE(datasets::ImpossibleGnss(f).find("covariance"), std::string::npos);
  // No fix: NavSatFix carries NaN positions; only the satellites are checked.
  f.status = fusion::GnssStatus::kNone;
  f.lat_deg = std::nan("");
  EXPECT_EQ(datasets::ImpossibleGnss(f), "");

  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  EXPECT_EQ(datasets::ImpossiblePose(T), "");
  T.linear()(0, 0) = 2.0;
  EXPECT_NE(datasets::ImpossiblePose(T).find("rotation"), std::string::npos);
  T.linear()(0, 0) = std::nan("");
  EXPECT_NE(datasets::ImpossiblePose(T).find("finite"), std::string::npos);
  EXPECT_NE(datasets::ImpossibleLidarRate(0.0), "");
  EXPECT_NE(datasets::ImpossibleLidarRate(-10.0), "");
  EXPECT_EQ(datasets::ImpossibleLidarRate(10.0), "");
}

TEST(DatasetChecks, SaturatedImuIsDroppedAndCounted) {
  datasets::SensorLog log = glio_test::SyntheticLog(1.0, 64, 41);
  int changed = 0;
  for (feed::SensorMessage& m : log.messages) {
    auto* s = std::get_if<fusion::ImuSample>(&m);
    if (s != nullptr && s->t_s > 0.2 && s->t_s < 0.4) {
      s->accel_mps2.z() = (changed % 2 == 0) ? 1e6 : 1e300;
      ++changed;
    }
  }
  ASSERT_GT(changed, 10);
  for (const datasets::DatasetFormat format :
       {datasets::DatasetFormat::kBag, datasets::DatasetFormat::kKitti}) {
    const std::string path = format == datasets::DatasetFormat::kBag ? TempPath("saturated.bag")
                                                                     : TempPath("saturated_kitti");
    fs::remove_all(path);
    datasets::WriteOptions options;
    options.format = format;
    datasets::WriteDataset(path, log, options);
    datasets::ReadReport report;
    const datasets::SensorLog back = datasets::ReadSensorLog(path, {}, &report);
    EXPECT_EQ(report.impossible_imu_dropped, static_cast<std::size_t>(changed)) << path;
    for (const feed::SensorMessage& m : back.messages) {
      if (const auto* s = std::get_if<fusion::ImuSample>(&m)) {
        ASSERT_LT(s->accel_mps2.norm(), 100.0) << path << " t " << s->t_s;
      }
    }
    bool warned = false;
    for (const std::string& w : report.warnings)
      warned |= w.find("IMU samples") != std::string::npos;
    EXPECT_TRUE(warned) << path;
  }
}

TEST(DatasetChecks, ImpossibleGnssRejectsTheDatasetNamingFileLineAndField) {
  const datasets::SensorLog log = glio_test::SyntheticLog(0.6, 32, 42);
  const std::string dir = WriteKitti("gnss_bad_kitti", log);
  const fs::path gnss = fs::path(dir) / "gnss.csv";
  const std::string original = ReadText(gnss);
  // Line 3 of the file (index 2) is the second fix; its status (column 5) is 1 (single).
  const std::string row = LineOf(gnss, 2);
  const auto replace_cell = [&](int column, const std::string& value) {
    std::vector<std::string> cells;
    std::stringstream ss(row);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    cells[static_cast<std::size_t>(column)] = value;
    std::string joined;
    for (std::size_t i = 0; i < cells.size(); ++i) joined += (i ? "," : "") + cells[i];
    WriteText(gnss, original);
    ReplaceLine(gnss, 2, joined);
  };
  replace_cell(1, "95");
  std::string error = ErrorOf(dir);
  EXPECT_NE(error.find("gnss.csv:3: latitude"), std::string::npos) << error;
  replace_cell(5, "1e30");
  error = ErrorOf(dir);
  EXPECT_NE(error.find("gnss.csv:3: num_sats"), std::string::npos) << error;
  replace_cell(6, "nan");
  error = ErrorOf(dir);
  EXPECT_NE(error.find("gnss.csv:3"), std::string::npos) << error;
  replace_cell(6, "-4");
  error = ErrorOf(dir);
  EXPECT_NE(error.find("gnss.csv:3: position_covariance"), std::string::npos) << error;
}

TEST(DatasetChecks, BadExtrinsicsAndRateAreRejected) {
  const datasets::SensorLog log = glio_test::SyntheticLog(0.5, 32, 43);
  const std::string dir = WriteKitti("calib_bad_kitti", log);
  const fs::path calib = fs::path(dir) / "calib.yaml";
  const std::string original = ReadText(calib);
  const auto replaced = [&](const std::string& key, const std::string& value) {
    std::istringstream in(original);
    std::string out, l;
    while (std::getline(in, l)) out += (l.rfind(key + ":", 0) == 0 ? key + ": " + value : l) + "\n";
    WriteText(calib, out);
    return ErrorOf(dir);
  };
  std::string error = replaced("T_body_lidar", "[2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0]");
  EXPECT_NE(error.find("T_body_lidar: not a rotation"), std::string::npos) << error;
  error = replaced("T_body_imu", "[.nan, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0]");
  EXPECT_NE(error.find("T_body_imu: not finite"), std::string::npos) << error;
  error = replaced("lidar_rate_hz", "0");
  EXPECT_NE(error.find("lidar_rate_hz"), std::string::npos) << error;
  error = replaced("lidar_rate_hz", "-5");
  EXPECT_NE(error.find("calib.yaml"), std::string::npos) << error;
  // The truth's geodetic origin (written by the synthetic log's metadata): a latitude past the
  // plane's bound, a missing altitude.
  ASSERT_NE(original.find("truth_origin: ["), std::string::npos);
  error = replaced("truth_origin", "[95, 16.3, 180]");
  EXPECT_NE(error.find("calib.yaml:"), std::string::npos) << error;
  EXPECT_NE(error.find("truth_origin [95, 16.3, 180]: expected a latitude within +-84 deg"),
            std::string::npos)
      << error;
  error = replaced("truth_origin", "[48.2, 16.3]");
  EXPECT_NE(error.find("truth_origin must be [lat_deg, lon_deg, alt_m]"), std::string::npos)
      << error;
}

TEST(DatasetChecks, TimesTxtLinesAreDataNotHeaders) {
  const datasets::SensorLog log = glio_test::SyntheticLog(0.6, 32, 44);
  const std::string dir = WriteKitti("times_kitti", log);
  const fs::path times = fs::path(dir) / "times.txt";
  const std::string original = ReadText(times);
  datasets::ReadReport report;
  ASSERT_EQ(ErrorOf(dir, &report), "");
  const std::size_t scans = report.num_scans;
  // A leading space or '+' is still the same stamp: no scan is lost or shifted.
  const std::string second = LineOf(times, 1);
  ReplaceLine(times, 1, "  " + second);
  ASSERT_EQ(ErrorOf(dir, &report), "");
  EXPECT_EQ(report.num_scans, scans);
  WriteText(times, original);
  ReplaceLine(times, 1, "+" + second);
  ASSERT_EQ(ErrorOf(dir, &report), "");
  EXPECT_EQ(report.num_scans, scans);
  // "nan" or a word is an error naming the line, never a skipped header.
  WriteText(times, original);
  ReplaceLine(times, 1, "nan");
  EXPECT_NE(ErrorOf(dir).find("times.txt:2"), std::string::npos) << ErrorOf(dir);
  WriteText(times, original);
  ReplaceLine(times, 0, "stamp");
  EXPECT_NE(ErrorOf(dir).find("times.txt:1"), std::string::npos) << ErrorOf(dir);
}

TEST(DatasetChecks, ImpossiblePointTimesAreDroppedAndCounted) {
  datasets::SensorLog log = glio_test::SyntheticLog(0.5, 64, 45);
  std::size_t bad = 0;
  for (feed::SensorMessage& m : log.messages) {
    if (auto* c = std::get_if<fusion::PointCloud>(&m)) {
      c->time_offset_s[3] = 1e30f;
      ++bad;
    }
  }
  // The bag reader refuses a time field spanning 1e30 s already; the KITTI side file took it.
  const std::string path = WriteKitti("point_times_kitti", log);
  datasets::ReadReport report;
  const datasets::SensorLog back = datasets::ReadSensorLog(path, {}, &report);
  EXPECT_EQ(report.impossible_point_times_dropped, bad);
  for (const feed::SensorMessage& m : back.messages) {
    if (const auto* c = std::get_if<fusion::PointCloud>(&m)) {
      for (float t : c->time_offset_s) ASSERT_LT(t, 1.0f);
    }
  }
}

TEST(DatasetChecks, FifoInPlaceOfAScanIsRefused) {
  const datasets::SensorLog log = glio_test::SyntheticLog(0.5, 32, 46);
  const std::string dir = WriteKitti("fifo_kitti", log);
  const fs::path scan = fs::path(dir) / "velodyne" / "000002.bin";
  fs::remove(scan);
  ASSERT_EQ(mkfifo(scan.c_str(), 0600), 0);
  // Before the fix this read blocked forever on the FIFO.
  const std::string error = ErrorOf(dir);
  EXPECT_NE(error.find("000002.bin: not a regular file"), std::string::npos) << error;
}

}  // namespace
