// GNSS in the fusion core: status check, Gauss-Krueger projection, T_W_G (ENU -> world)
// estimation and the distance health check. Sun et al., Remote Sensing 2024, sec. 2.1 (3), 2.2,
// 2.5, Eqs. (3)-(5).
#pragma once

#include <Eigen/Geometry>
#include <GeographicLib/TransverseMercator.hpp>
#include <vector>

#include "fusion/config.h"
#include "fusion/gnss_reject.h"
#include "fusion/types.h"

namespace fusion {

// Gauss-Krueger (transverse Mercator, scale 1 on the central meridian, WGS84) plane frame G
// about an origin: x east, y north (grid north), z up (ellipsoidal height minus the origin's).
class GaussKruger {
 public:
  GaussKruger(double lat0_deg, double lon0_deg, double alt0_m);
  // Geodetic -> plane coordinates relative to the origin, metres (Eq. 3: p^G - p^G_0).
  Eigen::Vector3d Forward(double lat_deg, double lon_deg, double alt_m) const;
  // Plane coordinates -> geodetic (degrees, metres).
  void Reverse(const Eigen::Vector3d& p_enu_m,
               double* lat_deg,
               double* lon_deg,
               double* alt_m) const;

 private:
  GeographicLib::TransverseMercator tm_;
  double lon0_deg_ = 0.0;
  double alt0_m_ = 0.0;
  double x0_m_ = 0.0;
  double y0_m_ = 0.0;
};

// Sec. 2.1 (3): a fix without a solution or with fewer than `min_satellites` is discarded.
GnssReject CheckGnssStatus(const GnssFix& fix, int min_satellites);

// Horizontal 1-sigma of a fix: its reported covariance, floored by the status' config sigma.
double GnssSigma(const Config& config, const GnssFix& fix);

// Eq. (5): (sigma_k^G)^2 = ||T_W_G p_k^G - p_hat_k^W||^2 must lie in (0, d_G^2). The squared
// distance is returned through `distance_sq_m2`.
bool GnssHealthy(const Eigen::Vector3d& p_world_from_gnss,
                 const Eigen::Vector3d& p_world_predicted,
                 double health_distance_m,
                 double* distance_sq_m2);

// Sec. 2.5: the registration's translation over dt+ is checked against the GNSS translation
// over the same interval; true = differs by more than rho (fall back to the GNSS translation).
bool RegistrationDisagreesWithGnss(const Eigen::Vector3d& delta_registration_m,
                                   const Eigen::Vector3d& delta_gnss_m,
                                   double rho_m);

// T_W_G estimation (beyond the paper's surveyed alignment). The paper takes the orientation of
// G from the IMU, which has no absolute heading; both frames have z against gravity, so T_W_G is
// a yaw and a translation. The translation comes from the first healthy fix (antenna lever arm
// removed through the odometry's antenna position); the yaw from a 2-D least-squares (Umeyama /
// Kabsch) fit of the GNSS antenna track to the odometry antenna track once it spans
// `gnss_yaw_baseline_m`, refined until `gnss_yaw_freeze_m` of track. The fix latency is fitted
// with the translation (beyond the paper): a receiver stamps a fix when it is computed, a
// tenth of a second after its epoch (PX4's EKF2_GPS_DELAY default, 110 ms), so on the move the
// fixes trail the odometry's antenna by its speed times the latency. Fitted as part of the
// translation, that trail put the moving track's 0.07 m (field, seed 2, latency 0.11 s: the
// fixes at rest said otherwise) into T_W_G for the whole run. The fixes at rest and those on the
// move tell the two apart; a track with no speed change cannot, and the latency's prior decides.
// The limits of the track alignment: the travel before its first yaw and until it freezes, and
// the prior 1-sigma of the fix latency it estimates with them (0: no latency).
struct EnuAlignmentLimits {
  double baseline_m = 5.0;
  double freeze_m = 40.0;
  double latency_sigma_s = 0.0;
};

class EnuAlignment {
 public:
  void Reset();
  // A healthy fix stamped t_s: antenna in G, and the odometry's antenna position in W at t_s.
  void AddPair(double t_s,
               const Eigen::Vector3d& p_enu_antenna,
               const Eigen::Vector3d& p_world_antenna,
               double sigma_m,
               const EnuAlignmentLimits& limits);
  bool has_translation() const { return has_translation_; }
  bool has_yaw() const { return has_yaw_; }
  bool frozen() const { return frozen_; }
  double yaw_rad() const { return yaw_rad_; }
  double track_length_m() const { return track_length_m_; }
  // 1-sigma of the fixes it was solved from (the root of the mean inverse weight).
  double sigma_m() const { return sigma_m_; }
  // The fix latency estimated with the translation (0 without a latency prior) and its variance.
  double latency_s() const { return latency_s_; }
  double latency_var_s2() const { return latency_var_s2_; }
  // ENU -> world; identity rotation and first-fix translation until the yaw is known.
  const Eigen::Isometry3d& T_world_enu() const { return T_world_enu_; }

 private:
  void Solve(double latency_sigma_s);
  std::vector<double> t_s_;
  std::vector<Eigen::Vector3d> enu_;
  std::vector<Eigen::Vector3d> world_;
  std::vector<double> weight_;
  Eigen::Isometry3d T_world_enu_ = Eigen::Isometry3d::Identity();
  bool has_translation_ = false;
  bool has_yaw_ = false;
  bool frozen_ = false;
  double yaw_rad_ = 0.0;
  double track_length_m_ = 0.0;
  double sigma_m_ = 0.0;
  double latency_s_ = 0.0;
  double latency_var_s2_ = 0.0;
};

}  // namespace fusion
