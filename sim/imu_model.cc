// IMU noise presets and the discrete-time noise model.
// Presets: Xsens MTi-630 data sheet (industrial MEMS): gyro 0.007 deg/s/sqrt(Hz), in-run bias
// stability 8 deg/h; accelerometer 60 ug/sqrt(Hz), 15 ug; range 2000 deg/s, 10 g. Low-cost
// MTi-1 class: 0.007 deg/s/sqrt(Hz), 10 deg/h, 120 ug/sqrt(Hz), 16 g.
#include "sim/imu_model.h"

#include <algorithm>
#include <cmath>

#include "common/units.h"

using glio::units::kDegToRad;

namespace sim {
namespace {

constexpr double kG_mps2 = 9.80665;

struct Preset {
  double gyro_noise_dps_rthz;
  double gyro_bias_instability_dph;
  double accel_noise_ug_rthz;
  double accel_bias_instability_ug;
  double gyro_turn_on_dps;
  double accel_turn_on_mg;
  double gyro_range_dps;
  double accel_range_g;
};

constexpr Preset kMti630 = {0.007, 8.0, 60.0, 15.0, 0.05, 1.0, 2000.0, 10.0};
constexpr Preset kMti1 = {0.007, 10.0, 120.0, 40.0, 0.2, 5.0, 2000.0, 16.0};

double Pick(double override_value, double preset_value) {
  return override_value >= 0.0 ? override_value : preset_value;
}

Eigen::Vector3d NormalVec(Rng* rng) {
  const double x = rng->Normal();
  const double y = rng->Normal();
  const double z = rng->Normal();
  return {x, y, z};
}

Eigen::Vector3d Saturate(const Eigen::Vector3d& v, double range) {
  return v.cwiseMax(-range).cwiseMin(range);
}

}  // namespace

double BiasRandomWalkFromInstability(double bias_instability) {
  return 0.664 * bias_instability * std::sqrt(3.0 / kBiasInstabilityTau_s);
}

ImuNoiseParams ResolveImuNoise(const ImuConfig& c) {
  const Preset& p = c.preset == "mti_1" ? kMti1 : kMti630;
  ImuNoiseParams n;
  n.gyro_noise_density_radps_rthz =
      Pick(c.gyro_noise_density_dps_rthz, p.gyro_noise_dps_rthz) * kDegToRad;
  n.gyro_bias_random_walk_radps2_rthz = BiasRandomWalkFromInstability(
      Pick(c.gyro_bias_instability_dph, p.gyro_bias_instability_dph) * kDegToRad / 3600.0);
  n.accel_noise_density_mps2_rthz =
      Pick(c.accel_noise_density_ug_rthz, p.accel_noise_ug_rthz) * 1e-6 * kG_mps2;
  n.accel_bias_random_walk_mps3_rthz = BiasRandomWalkFromInstability(
      Pick(c.accel_bias_instability_ug, p.accel_bias_instability_ug) * 1e-6 * kG_mps2);
  n.gyro_turn_on_bias_radps = Pick(c.gyro_turn_on_bias_dps, p.gyro_turn_on_dps) * kDegToRad;
  n.accel_turn_on_bias_mps2 = Pick(c.accel_turn_on_bias_mg, p.accel_turn_on_mg) * 1e-3 * kG_mps2;
  n.scale_error = c.scale_error_ppm * 1e-6;
  n.misalignment_rad = c.misalignment_mrad * 1e-3;
  n.gyro_range_radps = Pick(c.gyro_range_dps, p.gyro_range_dps) * kDegToRad;
  n.accel_range_mps2 = Pick(c.accel_range_g, p.accel_range_g) * kG_mps2;
  return n;
}

ImuState InitImuState(const ImuNoiseParams& params, Rng* rng) {
  ImuState s;
  s.gyro_bias_radps = params.gyro_turn_on_bias_radps * NormalVec(rng);
  s.accel_bias_mps2 = params.accel_turn_on_bias_mps2 * NormalVec(rng);
  s.gyro_scale = params.scale_error * NormalVec(rng);
  s.accel_scale = params.scale_error * NormalVec(rng);
  return s;
}

void DrawImuMisalignment(const ImuNoiseParams& params, Rng* rng, ImuState* state) {
  if (!(params.misalignment_rad > 0.0)) return;
  for (Eigen::Matrix3d* A : {&state->gyro_misalignment, &state->accel_misalignment}) {
    *A = Eigen::Matrix3d::Identity();
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        if (i != j) (*A)(i, j) = params.misalignment_rad * rng->Normal();
      }
    }
  }
  state->misaligned = true;
}

fusion::ImuSample SampleImu(const ImuNoiseParams& params,
                            double t_s,
                            double dt_s,
                            const Eigen::Vector3d& true_accel_imu_mps2,
                            const Eigen::Vector3d& true_gyro_imu_radps,
                            ImuState* state,
                            Rng* rng) {
  fusion::ImuSample out;
  out.t_s = t_s;
  // Discrete white noise: sigma_d = sigma_c / sqrt(dt).
  const double inv_sqrt_dt = 1.0 / std::sqrt(dt_s);
  const Eigen::Vector3d gyro_white =
      params.gyro_noise_density_radps_rthz * inv_sqrt_dt * NormalVec(rng);
  const Eigen::Vector3d accel_white =
      params.accel_noise_density_mps2_rthz * inv_sqrt_dt * NormalVec(rng);
  // Non-orthogonal axes first, then each axis' own scale factor.
  const Eigen::Vector3d true_gyro =
      state->misaligned ? Eigen::Vector3d(state->gyro_misalignment * true_gyro_imu_radps)
                        : true_gyro_imu_radps;
  const Eigen::Vector3d true_accel =
      state->misaligned ? Eigen::Vector3d(state->accel_misalignment * true_accel_imu_mps2)
                        : true_accel_imu_mps2;
  out.gyro_radps = Saturate(true_gyro.cwiseProduct(Eigen::Vector3d::Ones() + state->gyro_scale) +
                                state->gyro_bias_radps + gyro_white,
                            params.gyro_range_radps);
  out.accel_mps2 = Saturate(true_accel.cwiseProduct(Eigen::Vector3d::Ones() + state->accel_scale) +
                                state->accel_bias_mps2 + accel_white,
                            params.accel_range_mps2);
  // Bias random walk: sigma_c * sqrt(dt) per step.
  const double sqrt_dt = std::sqrt(dt_s);
  state->gyro_bias_radps += params.gyro_bias_random_walk_radps2_rthz * sqrt_dt * NormalVec(rng);
  state->accel_bias_mps2 += params.accel_bias_random_walk_mps3_rthz * sqrt_dt * NormalVec(rng);
  return out;
}

}  // namespace sim
