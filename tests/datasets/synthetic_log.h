// A small synthetic SensorLog for dataset tests: IMU at 200 Hz, GNSS at 10 Hz, 16-beam sweeps at
// 10 Hz, truth at 100 Hz, in feeding order (publish time, ties IMU < GNSS < scan).
#pragma once

#include <algorithm>
#include <cmath>

#include "datasets/dataset.h"
#include "worlds/rng.h"

namespace glio_test {

inline fusion::PointCloud SyntheticSweep(double t_start_s, int num_points, worlds::Rng* rng) {
  fusion::PointCloud cloud;
  cloud.t_start_s = t_start_s;
  for (int i = 0; i < num_points; ++i) {
    const double frac = static_cast<double>(i) / num_points;
    const double yaw = -6.283185307179586 * frac;  // clockwise
    const double range = rng->Uniform(2.0, 30.0);
    const double elev = (static_cast<double>(i % 16) - 7.5) * 0.035;
    cloud.points_lidar.emplace_back(static_cast<float>(range * std::cos(yaw) * std::cos(elev)),
                                    static_cast<float>(range * std::sin(yaw) * std::cos(elev)),
                                    static_cast<float>(range * std::sin(elev)));
    cloud.time_offset_s.push_back(static_cast<float>(frac * 0.1));
    cloud.ring.push_back(static_cast<std::uint16_t>(i % 16));
    cloud.intensity.push_back(static_cast<float>(rng->Uniform(0.0, 255.0)));
  }
  return cloud;
}

inline datasets::SensorLog SyntheticLog(double duration_s,
                                        int points_per_scan,
                                        std::uint64_t seed) {
  worlds::Rng rng(seed);
  datasets::SensorLog log;
  log.metadata.lidar_model = "vlp16";
  log.metadata.source = "synthetic";
  log.metadata.truth_origin = fusion::Geodetic{48.2, 16.3, 180.25};
  for (int i = 0; i * 0.005 < duration_s; ++i) {
    fusion::ImuSample s;
    s.t_s = datasets::QuantizeStamp(i * 0.005);
    s.accel_mps2 =
        Eigen::Vector3d(rng.Normal(0, 0.1), rng.Normal(0, 0.1), 9.81 + rng.Normal(0, 0.1));
    s.gyro_radps = Eigen::Vector3d(rng.Normal(0, 0.01), rng.Normal(0, 0.01), rng.Normal(0, 0.01));
    log.messages.push_back(s);
  }
  for (int i = 0; i * 0.1 < duration_s; ++i) {
    fusion::GnssFix f;
    f.t_s = datasets::QuantizeStamp(i * 0.1 + 0.05);
    f.lat_deg = 30.5 + rng.Normal(0, 1e-6);
    f.lon_deg = 114.3 + rng.Normal(0, 1e-6);
    f.alt_m = 20.0 + rng.Normal(0, 0.1);
    f.status = static_cast<fusion::GnssStatus>(i % 4);
    f.num_sats = 5 + i % 10;
    f.position_cov_enu_m2 = Eigen::Vector3d(0.01 * (1 + i % 3), 0.02, 0.05).asDiagonal();
    f.position_cov_enu_m2(0, 1) = f.position_cov_enu_m2(1, 0) = 0.001 * i;
    log.messages.push_back(f);
    log.messages.push_back(SyntheticSweep(datasets::QuantizeStamp(i * 0.1), points_per_scan, &rng));
  }
  std::stable_sort(log.messages.begin(), log.messages.end(),
                   [](const feed::SensorMessage& a, const feed::SensorMessage& b) {
                     const double ta = datasets::MessageArrival(a),
                                  tb = datasets::MessageArrival(b);
                     if (ta != tb) return ta < tb;
                     return datasets::MessageRank(a) < datasets::MessageRank(b);
                   });
  for (int i = 0; i * 0.01 < duration_s; ++i) {
    fusion::StampedPose p;
    p.t_s = datasets::QuantizeStamp(i * 0.01);
    p.T_world_body = fusion::MakePose({0.5 * p.t_s, 0.1 * p.t_s, 0.0}, 0.0, 0.01, 0.2 * p.t_s);
    log.truth.push_back(p);
  }
  return log;
}

}  // namespace glio_test
