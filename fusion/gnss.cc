// GNSS status check, Gauss-Krueger projection, T_W_G estimation and health check.
// Reference: Sun et al., "GNSS/LiDAR/IMU Fusion Odometry Based on Tightly-Coupled Nonlinear
// Observer in Orchard", Remote Sensing 16(16):2907, 2024, doi:10.3390/rs16162907.
#include "fusion/gnss.h"

#include <GeographicLib/Constants.hpp>
#include <algorithm>
#include <cmath>

namespace fusion {

GaussKruger::GaussKruger(double lat0_deg, double lon0_deg, double alt0_m)
    // Gauss-Krueger: transverse Mercator with unit scale on the central meridian (UTM uses 0.9996).
    : tm_(GeographicLib::Constants::WGS84_a(), GeographicLib::Constants::WGS84_f(), 1.0),
      lon0_deg_(lon0_deg),
      alt0_m_(alt0_m) {
  tm_.Forward(lon0_deg_, lat0_deg, lon0_deg, x0_m_, y0_m_);
}

Eigen::Vector3d GaussKruger::Forward(double lat_deg, double lon_deg, double alt_m) const {
  double x = 0.0;
  double y = 0.0;
  tm_.Forward(lon0_deg_, lat_deg, lon_deg, x, y);
  // Eq. (3): t^G = p^G - p^G_0.
  return {x - x0_m_, y - y0_m_, alt_m - alt0_m_};
}

void GaussKruger::Reverse(const Eigen::Vector3d& p_enu_m,
                          double* lat_deg,
                          double* lon_deg,
                          double* alt_m) const {
  tm_.Reverse(lon0_deg_, p_enu_m.x() + x0_m_, p_enu_m.y() + y0_m_, *lat_deg, *lon_deg);
  *alt_m = p_enu_m.z() + alt0_m_;
}

const char* ToString(GnssReject r) {
  switch (r) {
    case GnssReject::kNone:
      return "accepted";
    case GnssReject::kNoFix:
      return "no_fix";
    case GnssReject::kFewSatellites:
      return "few_satellites";
    case GnssReject::kHealthDistance:
      return "health_distance";
    case GnssReject::kNotAligned:
      return "not_aligned";
    case GnssReject::kStale:
      return "stale";
    case GnssReject::kInnovation:
      return "innovation_chi2";
    case GnssReject::kDisplacement:
      return "displacement_chi2";
  }
  return "accepted";
}

GnssReject CheckGnssStatus(const GnssFix& fix, int min_satellites) {
  if (fix.status == GnssStatus::kNone) return GnssReject::kNoFix;
  if (!std::isfinite(fix.lat_deg) || !std::isfinite(fix.lon_deg) || !std::isfinite(fix.alt_m)) {
    return GnssReject::kNoFix;
  }
  // Sec. 2.1 (3): fewer than four satellites, the receiver state is unreliable.
  if (fix.num_sats < min_satellites) return GnssReject::kFewSatellites;
  return GnssReject::kNone;
}

double GnssSigma(const Config& config, const GnssFix& fix) {
  double floor_m = config.gnss.sigma_single_m;
  if (fix.status == GnssStatus::kFixed) floor_m = config.gnss.sigma_fixed_m;
  if (fix.status == GnssStatus::kFloat) floor_m = config.gnss.sigma_float_m;
  const double var = std::max(fix.position_cov_enu_m2(0, 0), fix.position_cov_enu_m2(1, 1));
  const double reported = std::isfinite(var) && var > 0.0 ? std::sqrt(var) : 0.0;
  return std::max(floor_m, reported);
}

bool GnssHealthy(const Eigen::Vector3d& p_world_from_gnss,
                 const Eigen::Vector3d& p_world_predicted,
                 double health_distance_m,
                 double* distance_sq_m2) {
  // Eq. (5): 0 <= (sigma^G_k)^2 < (d_G)^2. The paper's strict lower bound would reject a fix
  // that agrees exactly with the prediction; we accept it.
  const double d2 = (p_world_from_gnss - p_world_predicted).squaredNorm();
  if (distance_sq_m2 != nullptr) *distance_sq_m2 = d2;
  return std::isfinite(d2) && d2 < health_distance_m * health_distance_m;
}

bool RegistrationDisagreesWithGnss(const Eigen::Vector3d& delta_registration_m,
                                   const Eigen::Vector3d& delta_gnss_m,
                                   double rho_m) {
  return (delta_registration_m - delta_gnss_m).norm() > rho_m;
}

void EnuAlignment::Reset() { *this = EnuAlignment(); }

void EnuAlignment::AddPair(double t_s,
                           const Eigen::Vector3d& p_enu_antenna,
                           const Eigen::Vector3d& p_world_antenna,
                           double sigma_m,
                           const EnuAlignmentLimits& limits) {
  if (frozen_) return;
  if (!has_translation_) {
    // Eq. (4): origin of G aligned with the antenna's world position at the first healthy fix.
    T_world_enu_ = Eigen::Isometry3d::Identity();
    T_world_enu_.translation() = p_world_antenna - p_enu_antenna;
    has_translation_ = true;
  }
  if (!world_.empty()) {
    track_length_m_ =
        std::max(track_length_m_, (p_world_antenna - world_.front()).head<2>().norm());
  }
  t_s_.push_back(t_s);
  enu_.push_back(p_enu_antenna);
  world_.push_back(p_world_antenna);
  weight_.push_back(1.0 / std::max(1e-6, sigma_m * sigma_m));
  if (track_length_m_ >= limits.baseline_m) Solve(limits.latency_sigma_s);
  if (has_yaw_ && track_length_m_ >= limits.freeze_m) {
    frozen_ = true;
    t_s_.clear();
    enu_.clear();
    world_.clear();
    weight_.clear();
  }
}

void EnuAlignment::Solve(double latency_sigma_s) {
  // The odometry antenna's velocity at each fix (central differences of the track; 0 where the
  // stamps do not advance).
  const std::size_t n = enu_.size();
  std::vector<Eigen::Vector3d> v(n, Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < n && n > 1; ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1;
    const std::size_t b = std::min(n - 1, i + 1);
    const double dt = t_s_[b] - t_s_[a];
    if (dt > 1e-6) v[i] = (world_[b] - world_[a]) / dt;
  }
  double sw = 0.0;
  for (const double w : weight_) sw += w;
  sigma_m_ = std::sqrt(static_cast<double>(n) / sw);
  // A fix stamped t_i is the antenna at t_i - L: R g_i + t = w_i - v_i L. Alternately: the yaw by
  // a weighted 2-D Kabsch of the centred G track onto the centred W track taken back by the
  // latency, then the translation and the latency given the yaw, by weighted least squares with
  // the latency's prior N(0, latency_sigma_s^2) (z is a plain offset). Three rounds: the yaw
  // hardly depends on the latency (a trail along a straight track does not turn it).
  const bool with_latency = latency_sigma_s > 0.0;
  double latency = 0.0;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  for (int round = 0; round < 3; ++round) {
    Eigen::Vector3d cg = Eigen::Vector3d::Zero();
    Eigen::Vector3d cw = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      cg += weight_[i] * enu_[i];
      cw += weight_[i] * (world_[i] - v[i] * latency);
    }
    cg /= sw;
    cw /= sw;
    double s_cos = 0.0;
    double s_sin = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector2d g = (enu_[i] - cg).head<2>();
      const Eigen::Vector2d w = (world_[i] - v[i] * latency - cw).head<2>();
      s_cos += weight_[i] * (g.x() * w.x() + g.y() * w.y());
      s_sin += weight_[i] * (g.x() * w.y() - g.y() * w.x());
    }
    yaw_rad_ = std::atan2(s_sin, s_cos);
    R = Eigen::AngleAxisd(yaw_rad_, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    if (!with_latency) {
      t = cw - R * cg;
      break;
    }
    // (t, L): w_i - R g_i = t + v_i L.
    Eigen::Matrix4d N = Eigen::Matrix4d::Zero();
    Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      Eigen::Matrix<double, 3, 4> A;
      A << Eigen::Matrix3d::Identity(), v[i];
      N += weight_[i] * A.transpose() * A;
      rhs += weight_[i] * A.transpose() * (world_[i] - R * enu_[i]);
    }
    N(3, 3) += 1.0 / (latency_sigma_s * latency_sigma_s);
    const Eigen::Vector4d x = N.ldlt().solve(rhs);
    t = x.head<3>();
    latency = x(3);
    latency_var_s2_ = N.inverse()(3, 3);
  }
  latency_s_ = latency;
  T_world_enu_ = Eigen::Isometry3d::Identity();
  T_world_enu_.linear() = R;
  T_world_enu_.translation() = t;
  has_yaw_ = true;
}

}  // namespace fusion
