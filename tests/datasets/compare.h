// Field-by-field comparison of SensorMessage streams for the dataset tests, and the file helpers
// they share.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "datasets/dataset.h"

namespace glio_test {

// Exact equality, except per-point times within time_tol_s (layouts that re-encode them).
inline void ExpectSameMessages(const std::vector<feed::SensorMessage>& expected,
                               const std::vector<feed::SensorMessage>& actual,
                               double time_tol_s = 0.0) {
  ASSERT_EQ(expected.size(), actual.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    ASSERT_EQ(expected[i].index(), actual[i].index()) << "message " << i;
    if (const auto* a = std::get_if<fusion::ImuSample>(&expected[i])) {
      const auto& b = std::get<fusion::ImuSample>(actual[i]);
      EXPECT_EQ(a->t_s, b.t_s) << "imu " << i;
      EXPECT_EQ(a->accel_mps2, b.accel_mps2) << "imu " << i;
      EXPECT_EQ(a->gyro_radps, b.gyro_radps) << "imu " << i;
    } else if (const auto* g = std::get_if<fusion::GnssFix>(&expected[i])) {
      const auto& h = std::get<fusion::GnssFix>(actual[i]);
      EXPECT_EQ(g->t_s, h.t_s) << "gnss " << i;
      EXPECT_EQ(g->lat_deg, h.lat_deg) << "gnss " << i;
      EXPECT_EQ(g->lon_deg, h.lon_deg) << "gnss " << i;
      EXPECT_EQ(g->alt_m, h.alt_m) << "gnss " << i;
      EXPECT_EQ(g->status, h.status) << "gnss " << i;
      EXPECT_EQ(g->num_sats, h.num_sats) << "gnss " << i;
      EXPECT_EQ(g->position_cov_enu_m2, h.position_cov_enu_m2) << "gnss " << i;
    } else {
      const auto& c = std::get<fusion::PointCloud>(expected[i]);
      const auto& d = std::get<fusion::PointCloud>(actual[i]);
      EXPECT_EQ(c.t_start_s, d.t_start_s) << "scan " << i;
      ASSERT_EQ(c.size(), d.size()) << "scan " << i;
      EXPECT_EQ(c.points_lidar, d.points_lidar) << "scan " << i;
      EXPECT_EQ(c.ring, d.ring) << "scan " << i;
      EXPECT_EQ(c.intensity, d.intensity) << "scan " << i;
      for (std::size_t k = 0; k < c.size(); ++k) {
        if (time_tol_s == 0.0) {
          ASSERT_EQ(c.time_offset_s[k], d.time_offset_s[k]) << "scan " << i << " point " << k;
        } else {
          ASSERT_NEAR(c.time_offset_s[k], d.time_offset_s[k], time_tol_s)
              << "scan " << i << " point " << k;
        }
      }
    }
  }
}

// The truth and the metadata a reader gives back for a written log (bag, MCAP).
inline void ExpectSameTruthAndMetadata(const datasets::SensorLog& expected,
                                       const datasets::SensorLog& actual) {
  EXPECT_EQ(actual.metadata.extrinsics.T_body_imu.matrix(),
            expected.metadata.extrinsics.T_body_imu.matrix());
  EXPECT_EQ(actual.metadata.lidar_model, expected.metadata.lidar_model);
  ASSERT_EQ(actual.metadata.truth_origin.has_value(), expected.metadata.truth_origin.has_value());
  if (expected.metadata.truth_origin) {
    EXPECT_EQ(actual.metadata.truth_origin->lat_deg, expected.metadata.truth_origin->lat_deg);
    EXPECT_EQ(actual.metadata.truth_origin->lon_deg, expected.metadata.truth_origin->lon_deg);
    EXPECT_EQ(actual.metadata.truth_origin->alt_m, expected.metadata.truth_origin->alt_m);
  }
  ASSERT_EQ(actual.truth.size(), expected.truth.size());
  for (std::size_t i = 0; i < expected.truth.size(); ++i) {
    EXPECT_EQ(actual.truth[i].t_s, expected.truth[i].t_s);
    EXPECT_TRUE(actual.truth[i].T_world_body.isApprox(expected.truth[i].T_world_body, 1e-12)) << i;
  }
}

// The glio::InputError of reading `path`, "" when it reads.
inline std::string ReadError(const std::string& path) {
  try {
    datasets::ReadSensorLog(path, {});
  } catch (const glio::InputError& e) {
    return e.what();
  }
  return "";
}

inline std::string TempPath(const std::string& name) {
  return std::string(GLIO_BINARY_DIR) + "/test_tmp_" + name;
}

// The whole file, byte for byte (empty when it cannot be read).
inline std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// `log` written as a KITTI-style folder in a fresh temporary folder `name`; returns its path.
inline std::string WriteKitti(const std::string& name, const datasets::SensorLog& log) {
  const std::string dir = TempPath(name);
  std::filesystem::remove_all(dir);
  datasets::WriteOptions options;
  options.format = datasets::DatasetFormat::kKitti;
  datasets::WriteDataset(dir, log, options);
  return dir;
}

}  // namespace glio_test
