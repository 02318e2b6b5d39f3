// Sensor statistics of the realism report: the IMU's Allan deviation from a static record and the
// LiDAR's range error at a flat wall, against the data sheets the models cite.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "common/units.h"
#include "harness/realism_stats.h"
#include "sim/embree_scene.h"
#include "sim/imu_model.h"
#include "sim/lidar.h"
#include "sim/simulator.h"

using glio::units::kRadToDeg;

namespace harness {
namespace {

constexpr double kG_mps2 = 9.80665;
constexpr double kWallDistanceM = 8.0;

void ImuStats(const Scenario& scenario, const RealismOptions& options, RealismReport* report) {
  const sim::ImuNoiseParams params = sim::ResolveImuNoise(scenario.imu);
  sim::Rng rng = sim::Rng::Derive(scenario.seed, 201);
  sim::ImuState state = sim::InitImuState(params, &rng);
  const double rate = scenario.imu.rate_hz;
  const auto n = static_cast<std::size_t>(options.imu_static_s * rate);
  std::vector<double> gyro_dph(n), accel_ug(n);
  for (std::size_t k = 0; k < n; ++k) {
    const fusion::ImuSample s =
        sim::SampleImu(params, static_cast<double>(k) / rate, 1.0 / rate,
                       Eigen::Vector3d(0.0, 0.0, kG_mps2), Eigen::Vector3d::Zero(), &state, &rng);
    gyro_dph[k] = s.gyro_radps.z() * kRadToDeg * 3600.0;
    accel_ug[k] = s.accel_mps2.z() / kG_mps2 * 1e6;
  }
  std::vector<int> ms;
  for (double m = 1.0; m < static_cast<double>(n) / 8.0; m *= 1.5) {
    const int mi = static_cast<int>(std::lround(m));
    if (ms.empty() || ms.back() != mi) ms.push_back(mi);
  }
  RealismCurves& c = report->curves;
  for (int m : ms) c.allan_tau_s.push_back(m / rate);
  c.allan_gyro_dph = AllanDeviation(gyro_dph, rate, ms);
  c.allan_accel_ug = AllanDeviation(accel_ug, rate, ms);
  c.gyro_noise_dps_rthz = params.gyro_noise_density_radps_rthz * kRadToDeg;
  c.accel_noise_ug_rthz = params.accel_noise_density_mps2_rthz / kG_mps2 * 1e6;
  // White noise: sigma(tau = 1 s) equals the noise density numerically.
  auto at_one_second = [&](const std::vector<double>& adev) {
    std::size_t best = 0;
    for (std::size_t i = 0; i < c.allan_tau_s.size(); ++i) {
      if (std::abs(std::log(c.allan_tau_s[i])) < std::abs(std::log(c.allan_tau_s[best]))) best = i;
    }
    return adev.empty() ? 0.0 : adev[best] * std::sqrt(c.allan_tau_s[best]);
  };
  const std::string sheet = scenario.imu.preset == "mti_1" ? "Xsens MTi-1 data sheet (preset)"
                                                           : "Xsens MTi-630 data sheet (preset)";
  report->stats.push_back({"imu", "gyro white noise from the Allan deviation at 1 s",
                           at_one_second(c.allan_gyro_dph) / 3600.0, "deg/s/sqrt(Hz)",
                           FormatNumber(c.gyro_noise_dps_rthz, 4) + " deg/s/sqrt(Hz)", sheet});
  report->stats.push_back({"imu", "accelerometer white noise from the Allan deviation at 1 s",
                           at_one_second(c.allan_accel_ug), "ug/sqrt(Hz)",
                           FormatNumber(c.accel_noise_ug_rthz, 0) + " ug/sqrt(Hz)", sheet});
  const double gyro_floor = c.allan_gyro_dph.empty() ? 0.0
                                                     : *std::min_element(c.allan_gyro_dph.begin(),
                                                                         c.allan_gyro_dph.end());
  const double b_dph = params.gyro_bias_random_walk_radps2_rthz /
                       (0.664 * std::sqrt(3.0 / sim::kBiasInstabilityTau_s)) * kRadToDeg * 3600.0;
  report->stats.push_back({"imu", "gyro Allan deviation floor (bias instability x 0.664)",
                           gyro_floor, "deg/h", FormatNumber(0.664 * b_dph, 2) + " deg/h", sheet});
}

void LidarStats(const Scenario& scenario, RealismReport* report) {
  // A wall across the LiDAR's +x axis, 40 m x 20 m, kWallDistanceM ahead.
  worlds::Mesh wall;
  const float d = static_cast<float>(kWallDistanceM);
  wall.vertices = {{d, -20.f, -10.f}, {d, 20.f, -10.f}, {d, 20.f, 10.f}, {d, -20.f, 10.f}};
  wall.triangles = {{0, 2, 1}, {0, 3, 2}};
  const sim::EmbreeScene scene(worlds::Mesh{}, wall, worlds::Mesh{});
  sim::LidarConfig config = scenario.lidar;
  config.dropout_prob = 0.0;
  // The beam calibration errors of the run (the simulator's stream for them).
  sim::Rng calibration = sim::Rng::Derive(
      scenario.seed, static_cast<std::uint64_t>(sim::SimStream::kLidarCalibration));
  const sim::LidarModel model(config, &calibration);
  sim::Rng rng = sim::Rng::Derive(scenario.seed, 202);
  const fusion::PointCloud cloud = sim::SimulateSweep(
      model, scene, [](double) { return Eigen::Isometry3d::Identity(); }, 0.0, &rng);
  std::vector<double> residual;
  for (const Eigen::Vector3f& p : cloud.points_lidar) {
    const double r = p.cast<double>().norm();
    if (p.x() <= 0.0 || std::abs(p.y()) > 10.0 || r <= 0.0) continue;
    residual.push_back(r - kWallDistanceM * r / p.x());
  }
  double mean = 0.0, var = 0.0;
  if (!residual.empty()) {
    mean = std::accumulate(residual.begin(), residual.end(), 0.0) /
           static_cast<double>(residual.size());
    for (double e : residual) var += (e - mean) * (e - mean);
    var /= static_cast<double>(residual.size());
  }
  const std::string published = scenario.lidar.preset == "vlp16"
                                    ? "3 cm accuracy (VLP-16)"
                                    : "1.5-10 cm (1 sigma) by return SNR (Ouster OS1)";
  report->stats.push_back({"lidar", "range error at a flat wall, 1 sigma", 100.0 * std::sqrt(var),
                           "cm", published,
                           scenario.lidar.preset == "vlp16"
                               ? "VLP-16 spec via NitinJSanket/RoboticsHardware"
                               : "Ouster OS1 data sheet (RS-Ruby Plus accuracy: none found)"});
  report->stats.push_back({"lidar", "range bias at a flat wall", 100.0 * mean, "cm",
                           "zero for Lambertian targets", "Ouster OS1 data sheet"});
}

}  // namespace

void SensorStats(const Scenario& scenario, const RealismOptions& options, RealismReport* report) {
  ImuStats(scenario, options, report);
  LidarStats(scenario, report);
}

}  // namespace harness
