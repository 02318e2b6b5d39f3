// Plausibility checks of recorded sensor data (see dataset_checks.h for the bounds' sources).
#include "datasets/dataset_checks.h"

#include <fmt/format.h>

#include <cmath>

namespace datasets {

std::string ImpossibleImu(const fusion::ImuSample& s) {
  if (!std::isfinite(s.t_s)) return "stamp: not finite";
  if (!s.accel_mps2.allFinite()) return "accel: not finite";
  if (!s.gyro_radps.allFinite()) return "gyro: not finite";
  if (s.accel_mps2.cwiseAbs().maxCoeff() > kImpossibleAccel_mps2) {
    return fmt::format("accel: {:.6g} m/s^2 is beyond any IMU range (> {:.0f})",
                       s.accel_mps2.cwiseAbs().maxCoeff(), kImpossibleAccel_mps2);
  }
  if (s.gyro_radps.cwiseAbs().maxCoeff() > kImpossibleGyro_radps) {
    return fmt::format("gyro: {:.6g} rad/s is beyond any IMU range (> {:.0f})",
                       s.gyro_radps.cwiseAbs().maxCoeff(), kImpossibleGyro_radps);
  }
  return "";
}

std::string ImpossibleGnss(const fusion::GnssFix& f) {
  if (!std::isfinite(f.t_s)) return "stamp: not finite";
  if (f.num_sats < 0 || f.num_sats > kMaxSatellites) {
    return fmt::format("num_sats: {} not in [0, {}]", f.num_sats, kMaxSatellites);
  }
  // A receiver without a fix may report anything (NavSatFix gives NaN): only fixes are checked.
  if (f.status == fusion::GnssStatus::kNone) return "";
  if (!(std::abs(f.lat_deg) <= 90.0)) {
    return fmt::format("latitude: {:.9g} deg not in [-90, 90]", f.lat_deg);
  }
  if (!(std::abs(f.lon_deg) <= 180.0)) {
    return fmt::format("longitude: {:.9g} deg not in [-180, 180]", f.lon_deg);
  }
  if (!(f.alt_m >= kMinAltitude_m && f.alt_m <= kMaxAltitude_m)) {
    return fmt::format("altitude: {:.9g} m not in [{:.0f}, {:.0f}]", f.alt_m, kMinAltitude_m,
                       kMaxAltitude_m);
  }
  const Eigen::Matrix3d& C = f.position_cov_enu_m2;
  if (!C.allFinite()) return "position_covariance: not finite";
  for (int i = 0; i < 3; ++i) {
    if (C(i, i) < 0.0) {
      return fmt::format("position_covariance: diagonal element {} is negative ({:.6g})", i,
                         C(i, i));
    }
  }
  return "";
}

std::string ImpossiblePose(const Eigen::Isometry3d& T) {
  if (!T.matrix().allFinite()) return "not finite";
  const Eigen::Matrix3d R = T.linear();
  const double orthonormality = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
  if (orthonormality > 1e-6 || std::abs(R.determinant() - 1.0) > 1e-6) {
    return fmt::format("not a rotation (|R^T R - I| = {:.3g}, det R = {:.6g})", orthonormality,
                       R.determinant());
  }
  return "";
}

std::string ImpossibleTruthOrigin(const fusion::Geodetic& g) {
  if (!(std::abs(g.lat_deg) <= 84.0) || !(std::abs(g.lon_deg) <= 180.0) ||
      !(g.alt_m >= kMinAltitude_m && g.alt_m <= kMaxAltitude_m)) {
    return fmt::format(
        "truth_origin [{:.9g}, {:.9g}, {:.6g}]: expected a latitude within +-84 deg, a longitude "
        "within +-180 deg and an altitude in [{}, {}] m",
        g.lat_deg, g.lon_deg, g.alt_m, kMinAltitude_m, kMaxAltitude_m);
  }
  return "";
}

std::string ImpossibleLidarRate(double rate_hz) {
  if (!(rate_hz > 0.0 && rate_hz <= 100.0)) {
    return fmt::format("lidar_rate_hz: {:.6g} not in (0, 100]", rate_hz);
  }
  return "";
}

}  // namespace datasets
