// The GNSS side of the GLIO odometry: the GNSS callback (Algorithm 1 lines 23-27: status check,
// projection, health check; Eqs. 3-5), the GNSS prior of a sweep (Eq. 7) and, after the
// registration, T_W_G (the tracks, or the GNSS filter of gnss_fusion: filter).
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "common/units.h"
#include "fusion/odometry_impl.h"

namespace fusion {

double Odometry::Impl::GnssWeight(double sigma_m) const {
  const double r2 = config_.gnss.registration_sigma_m * config_.gnss.registration_sigma_m;
  return r2 / (r2 + sigma_m * sigma_m);
}

Eigen::Vector3d Odometry::Impl::GnssBodyInWorld(const AcceptedFix& f,
                                                const Eigen::Quaterniond& q_world_body) const {
  // Lever arm: p_body = T_W_G p_antenna^G - R_W_R t_body_antenna.
  return WorldFromEnu() * f.p_enu_antenna - q_world_body * extrinsics_.T_body_antenna.translation();
}

bool Odometry::Impl::LosesGnssTrack() {
  // Mode gnss has nothing but the IMU through an outage: once the prediction has left d_G, every
  // fix fails Eq. (5) for ever. After kLostFixes consecutive such fixes the estimate is lost and
  // restarts from the fixes (ProcessGnssOnly).
  constexpr int kLostFixes = 10;
  return !UsesLidar() && ++health_streak_ >= kLostFixes;
}

GnssFixDecision Odometry::Impl::RejectFix(GnssReject reason) {
  ++scan_gnss_rejected_;
  scan_gnss_reject_ = reason;
  gnss_healthy_ = false;
  return {GnssOutcome::kRejected, reason};
}

GnssFixDecision Odometry::Impl::AddGnss(const GnssFix& f) {
  if (!UsesGnss()) return {GnssOutcome::kIgnored, GnssReject::kNone};  // lio/lo never read GNSS
  ++gnss_counts_.received;
  if (!(f.t_s > last_gnss_t_s_)) {
    ++faults_.out_of_order_gnss;
    scan_out_of_order_ = true;
    return {GnssOutcome::kOutOfOrder, GnssReject::kNone};
  }
  last_gnss_t_s_ = f.t_s;
  // Sec. 2.1 (3): status and satellites.
  const GnssReject status = CheckGnssStatus(f, config_.gnss.min_satellites);
  if (status == GnssReject::kNoFix) {
    ++gnss_counts_.rejected_no_fix;
    return RejectFix(status);
  }
  if (status == GnssReject::kFewSatellites) {
    ++gnss_counts_.rejected_few_satellites;
    return RejectFix(status);
  }
  if (!initialized_) {
    ++gnss_counts_.rejected_not_aligned;
    return RejectFix(GnssReject::kNotAligned);
  }
  AcceptedFix a;
  a.t_s = f.t_s;
  a.status = f.status;
  a.sigma_m = GnssSigma(config_, f);
  // Eq. (3): the projection's central meridian is the first usable fix's longitude.
  if (!projection_) {
    projection_.emplace(f.lat_deg, f.lon_deg, f.alt_m);
    gnss_origin_ = Geodetic{f.lat_deg, f.lon_deg, f.alt_m};
  }
  a.p_enu_antenna = projection_->Forward(f.lat_deg, f.lon_deg, f.alt_m);
  const GnssReject health = CheckFixAgainstPrediction(a, f.t_s);  // Eqs. (4)-(5)
  if (health != GnssReject::kNone) return RejectFix(health);
  health_streak_ = 0;
  ++gnss_counts_.accepted;
  ++scan_gnss_accepted_;
  gnss_healthy_ = true;
  fixes_.push_back(a);
  while (fixes_.size() > 64) fixes_.pop_front();
  return {GnssOutcome::kAccepted, GnssReject::kNone};
}

GnssReject Odometry::Impl::CheckFixAgainstPrediction(const AcceptedFix& a, double t_s) {
  // Predicted body pose at the fix time: the IMU-rate state (extrapolated by its velocity).
  Eigen::Vector3d p_pred = live_.p_world_body + live_.v_world_body * (t_s - live_.t_s);
  const Eigen::Vector3d p_pred_antenna =
      p_pred + live_.q_world_body * extrinsics_.T_body_antenna.translation();

  if (!alignment_.has_translation()) {
    // Eq. (4): the first precise-enough fix is the origin of T_W_G.
    if (a.sigma_m > 3.0 * config_.gnss.sigma_float_m) {
      ++gnss_counts_.rejected_not_aligned;
      return GnssReject::kNotAligned;
    }
    first_fix_world_antenna_ = p_pred_antenna;
    first_fix_enu_ = a.p_enu_antenna;
    return GnssReject::kNone;
  }
  bool healthy = false;
  if (!alignment_.has_yaw()) {
    // Before the yaw is known only distances can be compared: the track lengths from the origin
    // fix must agree to within d_G (Eq. 5 on the rotation-invariant part).
    const double d_g = (a.p_enu_antenna - first_fix_enu_).norm();
    const double d_w = (p_pred_antenna - first_fix_world_antenna_).norm();
    healthy = std::abs(d_g - d_w) < config_.gnss.health_distance_m;
  } else {
    // Eq. (5): health check against the predicted position (in W: through the filter's
    // correction of the odometry frame and its track yaw, identity without it).
    Eigen::Isometry3d T_pred = Eigen::Isometry3d::Identity();
    T_pred.linear() = live_.q_world_body.toRotationMatrix();
    T_pred.translation() = p_pred;
    const Eigen::Isometry3d T_out = CorrectedPose(T_pred);
    const Eigen::Vector3d p_gnss = GnssBodyInWorld(a, Eigen::Quaterniond(T_out.linear()));
    double d2 = 0.0;
    healthy = GnssHealthy(p_gnss, T_out.translation(), config_.gnss.health_distance_m, &d2);
  }
  if (!healthy && LosesGnssTrack()) gnss_lost_ = true;
  if (!healthy && !gnss_lost_) {
    ++gnss_counts_.rejected_health;
    ++faults_.gnss_jumps;
    scan_gnss_jump_ = true;
    return GnssReject::kHealthDistance;
  }
  return GnssReject::kNone;
}

void Odometry::Impl::ApplyGnssPrior(double t_end, bool hold_velocity, SweepPrior* prior) {
  const AcceptedFix* fix = prior->fix;
  const NavState at_fix = trajectory_.At(fix->t_s);
  const Eigen::Vector3d g = GnssBodyInWorld(*fix, at_fix.q_world_body);
  const double gnss_w = GnssWeight(fix->sigma_m);
  prior->gnss_weight = gnss_w;
  if (t_end - fix->t_s <= config_.gnss.sync_s) {
    // Eq. (7): p_i += kappa (p_i^G - p_i), v_i += kappa (v_i^G - v_i) at the synchronised fix,
    // applied to the whole sweep (kappa = w, see the file header of odometry.cc).
    NavState start = observer_.nav;
    start.p_world_body += gnss_w * (g - at_fix.p_world_body);
    if (config_.gnss.velocity_kappa > 0.0 && fixes_.size() >= 2) {
      // Eq. (8): v^G = (p_i^G - p_{i-1}^G) / dt over the previous accepted fix.
      const AcceptedFix* older = nullptr;
      for (const AcceptedFix& f : fixes_) {
        if (f.t_s < fix->t_s - 1e-6) older = &f;
      }
      if (older != nullptr) {
        const Eigen::Vector3d v_g = alignment_.T_world_enu().linear() *
                                    (fix->p_enu_antenna - older->p_enu_antenna) /
                                    (fix->t_s - older->t_s);
        start.v_world_body += config_.gnss.velocity_kappa * gnss_w * (v_g - at_fix.v_world_body);
      }
    }
    BuildImuTrajectory(start, t_end, &trajectory_, hold_velocity);
    prior->end = trajectory_.At(t_end);
  }
  prior->gnss_end = g + (prior->end.p_world_body - trajectory_.At(fix->t_s).p_world_body);
}

void Odometry::Impl::UpdateWorldFromEnu(const SweepPrior& prior,
                                        const SweepRegistration& reg,
                                        const Eigen::Isometry3d& T_meas,
                                        double t_prev,
                                        double t_end,
                                        bool keyframe,
                                        ScanRecord* rec) {
  // -- T_W_G: translation and yaw from the tracks (beyond the paper), using this sweep's
  // registered trajectory at the fix times; with gnss_fusion: filter, the filter (drift at a
  // keyframe, then the sweep's fixes) once the tracks gave a first T_W_G.
  const Eigen::Isometry3d correction = T_meas * prior.T_world_body.inverse();
  if (FiltersGnss()) {
    if (!reg.registered) {
      // No registration: the sweep followed the IMU prediction. Its drift is bounded here by a
      // tenth of the sweep's motion (an assumption: a bias-corrected IMU predicts 0.1 s of
      // ground-vehicle motion far better than that).
      const NavState& prior_end = prior.end;
      Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Zero();
      const NavState start = trajectory_.At(t_prev);
      const double d = (prior_end.p_world_body - start.p_world_body).norm();
      const double yaw =
          Eigen::AngleAxisd(prior_end.q_world_body * start.q_world_body.conjugate()).angle();
      cov.topLeftCorner<3, 3>().diagonal().setConstant(0.01 * d * d);
      cov(5, 5) = 0.01 * yaw * yaw;
      StoreRegistrationCovariance(cov, nullptr);
    }
    UpdateGnssFilter(correction, t_prev, t_end, keyframe || !reg.registered,
                     (T_meas * extrinsics_.T_body_lidar).translation(), rec);
  } else {
    AddAlignmentPairs(correction, t_prev, t_end);
  }
  while (!fixes_.empty() && fixes_.front().t_s < t_end - 1.0) fixes_.pop_front();
}

void Odometry::Impl::StoreRegistrationCovariance(const Eigen::Matrix<double, 6, 6>& cov,
                                                 ScanRecord* rec) {
  reg_cov_ = cov;
  const double floor2 =
      config_.gnss.registration_drift_floor_m * config_.gnss.registration_drift_floor_m;
  reg_cov_.topLeftCorner<3, 3>().diagonal().array() += floor2;
  if (rec == nullptr) return;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(reg_cov_.topLeftCorner<3, 3>());
  rec->reg_sigma_min_m = std::sqrt(std::max(0.0, es.eigenvalues()(0)));
  rec->reg_sigma_max_m = std::sqrt(std::max(0.0, es.eigenvalues()(2)));
  rec->reg_sigma_yaw_deg = std::sqrt(std::max(0.0, reg_cov_(5, 5))) * 180.0 / glio::units::kPi;
}

const Odometry::Impl::AcceptedFix* Odometry::Impl::LatestFix(double t_prev, double t_end) const {
  const AcceptedFix* fix = nullptr;
  for (const AcceptedFix& f : fixes_) {
    if (f.t_s > t_prev - 0.05 && f.t_s <= t_end + 1e-9 && (fix == nullptr || f.t_s > fix->t_s))
      fix = &f;
  }
  return fix;
}

}  // namespace fusion
