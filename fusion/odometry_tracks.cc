// T_W_G and the GNSS filter of the GLIO odometry (beyond the paper): the alignment pairs of the
// tracks (fusion/gnss.h), the heading-dead-reckoned track, the GNSS filter of gnss_fusion: filter
// (fusion/gnss_filter.h), and mode gnss's sweep without LiDAR.
#include <algorithm>
#include <cmath>

#include "common/heading.h"
#include "common/units.h"
#include "fusion/odometry_impl.h"
#include "fusion/odometry_internal.h"

namespace fusion {

void Odometry::Impl::AddAlignmentPairs(const Eigen::Isometry3d& correction,
                                       double t_prev,
                                       double t_end) {
  for (const AcceptedFix& f : fixes_) {
    if (!InSweep(f, t_prev, t_end)) continue;
    const Eigen::Isometry3d T_wb = correction * trajectory_.At(f.t_s).T_world_body();
    Eigen::Vector3d p_ant = T_wb * extrinsics_.T_body_antenna.translation();
    if (!UsesLidar() && !DeadReckonAntenna(f, T_wb, &p_ant)) continue;
    EnuAlignmentLimits limits;
    limits.baseline_m = config_.gnss.yaw_baseline_m;
    limits.freeze_m = config_.gnss.yaw_freeze_m;
    // Mode gnss dead-reckons its antenna track with the fixes' own steps, which trail as the
    // fixes do: no latency to see.
    limits.latency_sigma_s = UsesLidar() ? config_.gnss.latency_sigma_s : 0.0;
    alignment_.AddPair(f.t_s, f.p_enu_antenna, p_ant, f.sigma_m, limits);
  }
}

bool Odometry::Impl::DeadReckonAntenna(const AcceptedFix& f,
                                       const Eigen::Isometry3d& T_wb,
                                       Eigen::Vector3d* p_ant) {
  // The antenna track dead-reckoned along the body's heading (x forward) with the fixes' step
  // lengths, valid for a vehicle driving forwards. Mode gnss has no other track. (glio takes
  // the registered track, and its filter the track's yaw against the heading: gnss_filter.h.)
  // A step is taken once the fix moved kDrStepM: the white noise of the fixes lengthens a
  // step by about sigma^2 / (2 step), under 1 % for float fixes over a metre.
  constexpr double kDrStepM = 1.0;
  if (!dr_started_) {
    dr_world_ = *p_ant;
    dr_prev_enu_ = f.p_enu_antenna;
    dr_started_ = true;
  } else {
    const double step = (f.p_enu_antenna - dr_prev_enu_).head<2>().norm();
    if (step < kDrStepM) return false;
    Eigen::Vector3d heading = T_wb.linear().col(0);
    heading.z() = 0.0;
    if (heading.norm() > 1e-9) heading.normalize();
    dr_world_ += heading * step;
    dr_world_.z() = p_ant->z();
    dr_prev_enu_ = f.p_enu_antenna;
  }
  *p_ant = dr_world_;
  return true;
}

GnssFilterConfig GnssFilterConfigOf(const Config& config) {
  GnssFilterConfig fc;
  fc.bias_tau_s = {1.0, config.gnss.bias_tau_single_s, config.gnss.bias_tau_float_s,
                   config.gnss.bias_tau_fixed_s};
  fc.bias_fraction = config.gnss.bias_fraction;
  fc.latency_sigma_s = config.gnss.latency_sigma_s;
  fc.gate_chi2 = config.gnss.gate_chi2;
  fc.adaptive_window = config.gnss.adaptive_window;
  fc.realign_s = config.gnss.realign_s;
  fc.drift_scale_max = config.gnss.drift_scale_max;
  fc.drift_scale_vertical_max = config.gnss.drift_scale_vertical_max;
  fc.odometry_yaw_sigma_rad = config.gnss.odometry_yaw_sigma_deg * glio::units::kPi / 180.0;
  // The gyro's z axis (imu.gyro_*). Its bias after the static calibration is the mean of
  // calibration_s of white rate noise, N / sqrt(T), plus the in-run instability B it can wander
  // by. The in-run drift as a random walk whose Allan deviation K sqrt(tau / 3) reaches B at
  // tau = 100 s (an assumption: the flicker floor of an industrial MEMS gyro lies at 10^2-10^3 s
  // of averaging, e.g. the MTi-630 data sheet's Allan curve; the walk overstates the drift beyond).
  constexpr double kBiasInstabilityTauS = 100.0;
  const double n = config.imu.gyro_noise_density_dps_rthz * glio::units::kDegToRad;
  const double b = config.imu.gyro_bias_instability_dph * glio::units::kDegToRad / 3600.0;
  fc.gyro_heading = config.gnss.gyro_heading;
  fc.gyro_noise_density_radps_rthz = n;
  fc.gyro_bias_sigma_radps = std::sqrt(n * n / config.imu.calibration_s + b * b);
  fc.gyro_bias_walk_radps2_rthz = b * std::sqrt(3.0 / kBiasInstabilityTauS);
  fc.gyro_scale_sigma = config.imu.gyro_scale_error_ppm * 1e-6;
  fc.gravity_level = config.gnss.gravity_level;
  fc.gravity_mps2 = config.imu.gravity_mps2;
  fc.level_scale_max = config.gnss.level_scale_max;
  fc.accel_bias_sigma_mps2 = config.imu.accel_bias_sigma_mg * 1e-3 * config.imu.gravity_mps2;
  return fc;
}

void Odometry::Impl::StartGnssFilter(double t_end, const Eigen::Vector3d& sensor_odom) {
  // The first T_W_G from the tracks; its uncertainty is that of the fixes it came from, the yaw
  // over the track length (a lateral error sigma at each end of the baseline).
  GnssFilterConfig fc = GnssFilterConfigOf(config_);
  fc.alignment_sigma_m = alignment_.sigma_m();
  fc.alignment_sigma_rad =
      std::min(0.5, 2.0 * alignment_.sigma_m() / std::max(1e-3, alignment_.track_length_m()));
  // The latency as the alignment fitted it with T_W_G's translation (fusion/gnss.h), so the
  // filter starts where the alignment's fixes put both. That fit's variance takes each fix as
  // independent and is optimistic (the receiver's slow bias is common to the start's fixes: on
  // field and standard, seed 1, the fits were 3-4 sigma off, 0.074 s against the receiver's
  // 0.11 s and -0.026 s against 0). It is kept: the fixes do not shrink the latency's variance
  // (a consider state of theirs, gnss_filter.h), so it widens their innovation gate along the
  // motion by v sigma_L for the whole run, and divided by the white share of a fix's variance
  // it let false_fix's wrong fix, 0.3 m off, through the gate (seed 6: glio 0.026 -> 0.173 m).
  if (alignment_.latency_var_s2() > 0.0) {
    fc.latency_mean_s = alignment_.latency_s();
    fc.latency_sigma_s = std::sqrt(alignment_.latency_var_s2());
  }
  filter_ = GnssFilter(fc);
  filter_.Initialize(t_end);
  held_confirmed_seen_ = held_dropped_seen_ = 0;
  filter_T_world_enu0_ = alignment_.T_world_enu();
  if (fc.gravity_level) {
    level_config_.window_s = config_.gnss.level_window_s;
    level_config_.gravity_mps2 = config_.imu.gravity_mps2;
    level_config_.accel_noise_density_mps2_rthz =
        config_.imu.accel_noise_density_ug_rthz * 1e-6 * config_.imu.gravity_mps2;
    // The odometry's position error at each of a window's three times (1-sigma), what its second
    // difference does not cancel of the drift: an assumption, 5 mm, a few times the 1-2 mm a
    // registration claims (config.h, registration_drift_floor_m); over a 5 s window 0.011 deg.
    level_config_.position_sigma_m = 0.005;
    // The largest turn over a window: 5 deg, over 5 s at 1 m/s a centripetal 0.017 m/s^2, whose
    // change a 0.1 s offset turns into at most 0.07 mrad (gravity_level.h). Straight rows and the
    // headland's ends are windows; the U-turns are not.
    level_config_.max_turn_rad = 5.0 * glio::units::kDegToRad;
    filter_.StartLevel(calibration_.q_world_body.toRotationMatrix(),
                       pre_filter_drift_var_.head<2>());
    level_window_.Start(t_end, observer_.nav.p_world_body,
                        glio::HeadingRad(observer_.nav.q_world_body.toRotationMatrix()));
  }
  if (!fc.gyro_heading || !gyro_.started()) return;
  gyro_t_s_ = t_end;
  gyro_yaw_ = gyro_.YawAt(t_end);
  filter_.StartGyro(t_end - gyro_start_s_, gyro_yaw_, pre_filter_drift_var_.z(), sensor_odom);
}

void Odometry::Impl::UpdateGravityLevel(double t_end,
                                        bool faulty,
                                        const Eigen::Vector3d& sensor_odom) {
  if (!filter_.config().gravity_level) return;
  const Eigen::Vector3d& p = observer_.nav.p_world_body;
  const double heading = glio::HeadingRad(observer_.nav.q_world_body.toRotationMatrix());
  if (faulty) {
    // A gap, an out-of-order message or an implausible IMU in the sweep: the window's integral
    // or its positions are not to be trusted.
    level_window_.Start(t_end, p, heading);
    return;
  }
  LevelSample sample;
  if (level_window_.Finish(t_end, p, heading, level_config_, &sample)) {
    filter_.UpdateLevel(sample, sensor_odom);
  }
  gnss_counts_.level_updates = filter_.level_updates();
  gnss_counts_.level_drifts = filter_.level_drifts();
  gnss_counts_.level_rejected = filter_.level_rejected();
  gnss_counts_.level_scale_max = std::max(gnss_counts_.level_scale_max, filter_.level_scale());
  gnss_counts_.accel_bias_mg = filter_.accel_bias_mps2().norm() / (1e-3 * config_.imu.gravity_mps2);
}

void Odometry::Impl::UpdateGyroHeading(double t_end,
                                       bool drifted,
                                       bool faulty,
                                       const Eigen::Matrix3d& R_ob) {
  if (!filter_.config().gyro_heading || !gyro_.started()) return;
  const double yaw = gyro_.YawAt(t_end);
  filter_.PropagateGyro(std::max(0.0, t_end - gyro_t_s_), yaw - gyro_yaw_);
  gyro_t_s_ = t_end;
  gyro_yaw_ = yaw;
  const double odom_yaw = glio::HeadingRad(R_ob);
  if (gyro_break_) {
    // An IMU gap: the integration lost the turn over it. The reference restarts at the
    // published heading (its offset), the bias and scale error kept.
    gyro_offset_ = odom_yaw + filter_.RestartGyro() - yaw;
    gyro_break_ = false;
    ++gnss_counts_.gyro_restarts;
  }
  // At a keyframe, whose registration's heading error becomes the map's and so psi_c's drift
  // (AddDrift): the gyro's heading against the odometry's, with the registration's yaw variance
  // as the odometry's white heading noise.
  // A sweep with a fault (a gap, an out-of-order message, an implausible IMU) is not compared,
  // nor one in a turn: any offset between the sweep's pose and the IMU's time (the observer's
  // lag, a clock offset) reads as heading error times the rate. At a 20 deg/s U-turn 5 ms is
  // 0.1 deg (standard, seed 9: 0.12 deg taken for drift, glio 0.031 -> 0.058 m); below 1 deg/s
  // it is under a quarter of the 0.02 deg a registration claims.
  constexpr double kStraightRateRadps = 1.0 * glio::units::kDegToRad;
  const bool straight = std::abs(gyro_.yaw_rate_radps()) < kStraightRateRadps;
  if (drifted && !faulty && straight) {
    filter_.UpdateHeading(yaw + gyro_offset_ - odom_yaw, reg_cov_(5, 5));
  }
  gnss_counts_.heading_updates = filter_.heading_updates();
  gnss_counts_.heading_rejected = filter_.heading_rejected();
  gnss_counts_.heading_drifts = filter_.heading_drifts();
  gnss_counts_.gyro_bias_dps = filter_.gyro_bias_radps() * glio::units::kRadToDeg;
}

void Odometry::Impl::UpdateGnssFilter(const Eigen::Isometry3d& correction,
                                      double t_prev,
                                      double t_end,
                                      bool drifted,
                                      const Eigen::Vector3d& sensor_odom,
                                      ScanRecord* rec) {
  if (!filter_.initialized()) {
    if (drifted) pre_filter_drift_var_ += reg_cov_.diagonal().tail<3>();
    AddAlignmentPairs(correction, t_prev, t_end);
    if (alignment_.has_yaw()) {
      StartGnssFilter(t_end, sensor_odom);
      UpdateGyroHeading(t_end, true, rec->faults != 0, observer_.nav.T_world_body().linear());
    }
    return;
  }
  const Eigen::Vector3d lever = extrinsics_.T_body_antenna.translation();
  for (const AcceptedFix& f : fixes_) {
    if (!InSweep(f, t_prev, t_end)) continue;
    const NavState at = trajectory_.At(f.t_s);
    const Eigen::Isometry3d T_wb = correction * at.T_world_body();
    const GnssDecision d =
        filter_.Update(f.t_s, filter_T_world_enu0_ * f.p_enu_antenna, T_wb * lever,
                       correction.linear() * at.v_world_body, f.status, f.sigma_m,
                       reg_cov_.topLeftCorner<3, 3>(), T_wb.linear() * lever);
    rec->gnss_nis = filter_.last_nis();
    gnss_counts_.realignments = filter_.realignments();
    gnss_counts_.drift_scale_max = std::max(gnss_counts_.drift_scale_max, filter_.drift_scale());
    gnss_counts_.latency_s = filter_.latency_s();
    gnss_counts_.latency_updates = filter_.latency_updates();
    // A held fix is counted when its stream decides it: fused (accepted) when the stream has
    // passed for one window, or dropped (rejected, as inconsistent with a fix after it).
    const int confirmed = filter_.held_confirmed() - held_confirmed_seen_;
    const int dropped = filter_.held_dropped() - held_dropped_seen_;
    held_confirmed_seen_ = filter_.held_confirmed();
    held_dropped_seen_ = filter_.held_dropped();
    rec->gnss_filter_accepted += confirmed;
    gnss_counts_.used += confirmed;
    rec->gnss_filter_rejected += dropped;
    gnss_counts_.rejected_displacement += dropped;
    if (dropped > 0) rec->gnss_last_reject = GnssReject::kDisplacement;
    if (d == GnssDecision::kHeld) continue;
    if (d == GnssDecision::kAccepted) {
      ++rec->gnss_filter_accepted;
      ++gnss_counts_.used;
      rec->gnss_used = true;
      continue;
    }
    ++rec->gnss_filter_rejected;
    if (d == GnssDecision::kRejectedInnovation) {
      ++gnss_counts_.rejected_innovation;
      rec->gnss_last_reject = GnssReject::kInnovation;
    } else {
      ++gnss_counts_.rejected_displacement;
      rec->gnss_last_reject = GnssReject::kDisplacement;
    }
  }
  // The track's yaw against the heading (gnss_filter.h): the sweep's body pose in the odometry
  // frame into the straight-window constraint.
  const Eigen::Isometry3d T_ob = observer_.nav.T_world_body();
  CourseSample sample;
  if (course_window_.Add(filter_.config(), T_ob.translation(), T_ob.linear(), &sample)) {
    filter_.UpdateCourse(sample);
  }
  gnss_counts_.course_updates = filter_.course_updates();
  gnss_counts_.course_rejected = filter_.course_rejected();
  gnss_counts_.track_yaw_deg = filter_.track_yaw_rad() * glio::units::kRadToDeg;
  gnss_counts_.track_roll_deg = filter_.track_tilt_rad().x() * glio::units::kRadToDeg;
  gnss_counts_.track_pitch_deg = filter_.track_tilt_rad().y() * glio::units::kRadToDeg;
  if (drifted) {
    filter_.AddDrift(reg_cov_, sensor_odom);
  }
  UpdateGyroHeading(t_end, drifted, rec->faults != 0, T_ob.linear());
  UpdateGravityLevel(t_end, rec->faults != 0, sensor_odom);
  gnss_counts_.frame_yaw_sigma_deg = filter_.frame_yaw_sigma_rad() * glio::units::kRadToDeg;
}

std::optional<Eigen::Vector3d> Odometry::Impl::GnssOnlyPosition(double t_prev, double t_end) const {
  if (!alignment_.has_yaw()) return std::nullopt;
  const AcceptedFix* fix = LatestFix(t_prev, t_end);
  if (fix == nullptr) return std::nullopt;
  const NavState at_fix = trajectory_.At(fix->t_s);
  const Eigen::Vector3d g = GnssBodyInWorld(*fix, at_fix.q_world_body);
  // Carried to the sweep end by the IMU trajectory.
  return g + (trajectory_.At(t_end).p_world_body - at_fix.p_world_body);
}

void Odometry::Impl::ProcessGnssOnly(double t_prev,
                                     double t_end,
                                     Clock::time_point t0,
                                     ScanRecord* rec) {
  // Mode gnss: the IMU trajectory (Eq. 6) and, where a fix passed the checks, the observer of
  // Eq. (13) with the GNSS position and the propagated attitude (only the translation branch
  // moves: the IMU-propagated GNSS positions).
  BuildImuTrajectory(observer_.nav, t_end, &trajectory_);
  const NavState prior_end = trajectory_.At(t_end);
  const std::optional<Eigen::Vector3d> g = GnssOnlyPosition(t_prev, t_end);
  observer_.nav = prior_end;
  if (g && gnss_lost_ && fixes_.size() >= 2) {
    // Restart from the fixes: the position, and the velocity of the last two fixes.
    const AcceptedFix& last = fixes_.back();
    const AcceptedFix& before = fixes_[fixes_.size() - 2];
    if (last.t_s - before.t_s > 1e-3 && last.t_s - before.t_s < 1.0) {
      observer_.nav.p_world_body = *g;
      observer_.nav.v_world_body = WorldFromEnu().linear() *
                                   (last.p_enu_antenna - before.p_enu_antenna) /
                                   (last.t_s - before.t_s);
      observer_.accel_bias_mps2 = calibration_.accel_bias_mps2;
      gnss_lost_ = false;
      ++gnss_counts_.restarts;
    }
  }
  if (g) {
    Eigen::Isometry3d T_meas = prior_end.T_world_body();
    T_meas.translation() = *g;
    ObserverUpdate(config_.observer, T_meas, t_end - t_prev, &observer_);
    rec->gnss_used = true;
    rec->gnss_weight = 1.0;
    ++gnss_counts_.used;
  }
  AddAlignmentPairs(Eigen::Isometry3d::Identity(), t_prev, t_end);
  while (!fixes_.empty() && fixes_.front().t_s < t_end - 1.0) fixes_.pop_front();
  PublishScan(t_end, false, t0, Clock::now(), rec);
}

}  // namespace fusion
