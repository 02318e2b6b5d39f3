// The GLIO pipeline (Algorithm 1 of Sun et al., Remote Sensing 16:2907, 2024,
// doi:10.3390/rs16162907), read top to bottom in ProcessScan(). Where the paper is silent the
// details follow its bases: KISS-ICP (Vizzo et al., RA-L 2023, arXiv:2209.15397) for
// subsampling, the local map and the adaptive threshold; DLIO (Chen et al., ICRA 2023,
// arXiv:2203.03749) for IMU integration, deskewing and the observer.
//
// Choices beyond the paper (documented where they are made):
//  - GNSS weighting: a fix enters the observer input with weight w = s_reg^2 / (s_reg^2 + s_fix^2)
//    (s_fix from its covariance floored by status), and the prior's kappa of Eq. (7) is w, so a
//    float/single fix under canopy only nudges the estimate; the health gate (Eq. 5) still runs.
//  - kappa is applied as a rigid shift of the sweep's trajectory, so deskewing stays continuous.
//  - the rho check (sec. 2.5) only compares against fixes precise enough (sigma <= rho / 3) that
//    their noise alone cannot trip it.
//  - T_W_G's yaw is estimated from the GNSS and odometry tracks (fusion/gnss.h).
//  - ground points register point-to-plane, everything else point-to-point as in Eq. (9)
//    (fusion/registration.h: the ground-ring bias of point-to-point ICP).
//  - gnss_fusion: filter (the default): the LiDAR-inertial odometry runs as in mode lio and GNSS
//    corrects its output frame through a filter that models drift, alignment, receiver bias and
//    latency (fusion/gnss_filter.h: why fusing each fix as independent made glio worse than lio).
//    The GNSS-weighted prior and observer input above are gnss_fusion: paper.
#include "fusion/odometry.h"

#include "common/units.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "fusion/deskew.h"

namespace fusion {
namespace {

using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// End of a sweep: its start plus the largest point time offset (the start if the offsets do not
// match the points). One pass in float, which vectorises.
double ScanEnd(const PointCloud& c) {
  if (c.time_offset_s.size() != c.size()) return c.t_start_s;
  float max_dt = 0.0f;
  for (float dt : c.time_offset_s) max_dt = std::max(max_dt, dt);
  return c.t_start_s + static_cast<double>(max_dt);
}

}  // namespace

Odometry::Odometry(const Config& config, const Extrinsics& extrinsics)
    : config_(config),
      extrinsics_(extrinsics),
      gravity_world_mps2_(0.0, 0.0, -config.gravity_mps2),
      map_(config.voxel_size_m, config.max_points_per_voxel),
      ground_(config.ground),
      threshold_(config.max_range_m,
                 config.range_noise_m,
                 config.initial_threshold_m,
                 config.mode == Mode::kLo ? 0.1 : 0.0) {
  gains_.gamma1 = config.gamma1;
  gains_.gamma2 = config.gamma2;
  gains_.gamma3 = config.gamma3;
  gains_.gamma4 = config.gamma4;
  gains_.gamma5 = config.gamma5;
  gains_.accel_bias_max_mps2 = config.accel_bias_max_mps2;
  gains_.gyro_bias_max_radps = config.gyro_bias_max_radps;
  icp_config_.max_iterations = config.icp_max_iterations;
  icp_config_.convergence = config.icp_convergence;
  icp_config_.min_correspondences = config.min_correspondences;
  icp_config_.parallel = config.parallel;
}

Eigen::Isometry3d Odometry::OutputCorrection() const {
  return filter_.initialized() ? filter_.Correction() : Eigen::Isometry3d::Identity();
}

Eigen::Isometry3d Odometry::WorldFromEnu() const {
  return filter_.initialized() ? filter_.AlignmentCorrection() * filter_T_world_enu0_
                               : alignment_.T_world_enu();
}

// ---------------------------------------------------------------------------------------------
// IMU callback (Algorithm 1, lines 18-22).

void Odometry::AddImu(const ImuSample& s) {
  if (!UsesImu()) return;
  if (!(s.t_s > last_imu_t_s_) || !s.accel_mps2.allFinite() || !s.gyro_radps.allFinite()) {
    ++faults_.out_of_order_imu;
    scan_out_of_order_ = true;
    return;
  }
  if (last_imu_t_s_ > -1e299 && s.t_s - last_imu_t_s_ > config_.imu_max_gap_s) {
    ++faults_.imu_gaps;
    scan_imu_gap_ = true;
  }
  last_imu_t_s_ = s.t_s;
  if (!state_.initialized) {
    // Sec. 2.1 (2): collect the static period.
    calibration_samples_.push_back(s);
    if (s.t_s - calibration_samples_.front().t_s >= config_.imu_calibration_s)
      FinishCalibration(s.t_s);
    return;
  }
  imu_buffer_.push_back(s);
  PropagateLive(s);
  if (pending_scan_ && s.t_s >= pending_end_s_) {
    PointCloud c = std::move(*pending_scan_);
    pending_scan_.reset();
    ProcessScan(c, pending_end_s_);
  }
}

void Odometry::FinishCalibration(double t_s) {
  calibration_ =
      CalibrateStatic(calibration_samples_, extrinsics_.T_body_imu.linear(), config_.gravity_mps2);
  calibration_samples_.clear();
  calibration_samples_.shrink_to_fit();
  observer_.nav.t_s = t_s;
  observer_.nav.q_world_body = calibration_.q_world_body;
  observer_.gyro_bias_radps = calibration_.gyro_bias_radps;
  observer_.accel_bias_mps2 = calibration_.accel_bias_mps2;
  state_.initialized = true;
  state_.t_s = t_s;
  state_.T_world_body = observer_.nav.T_world_body();
  state_.gyro_bias_radps = observer_.gyro_bias_radps;
  state_.accel_bias_mps2 = observer_.accel_bias_mps2;
  live_ = observer_.nav;
  live_has_prev_ = false;
}

void Odometry::PropagateLive(const ImuSample& s) {
  // Algorithm 1 line 20: X_i = propagate(X_k, a_i, w_i), Eq. (6).
  const Eigen::Vector3d w =
      extrinsics_.T_body_imu.linear() * s.gyro_radps - observer_.gyro_bias_radps;
  Eigen::Vector3d alpha = Eigen::Vector3d::Zero();
  if (live_has_prev_ && s.t_s > live_prev_.t_s)
    alpha = (w - live_prev_.omega_body_radps) / (s.t_s - live_prev_.t_s);
  const BodyImu b = ImuToBody(s, extrinsics_.T_body_imu, observer_.gyro_bias_radps,
                              observer_.accel_bias_mps2, alpha);
  if (!live_has_prev_) {
    live_prev_ = b;
    live_prev_.t_s = live_.t_s;
    live_has_prev_ = true;
  }
  if (b.t_s > live_.t_s) {
    const ImuSegment seg = MakeSegment(live_, live_prev_, b, gravity_world_mps2_);
    live_ = Evaluate(seg, b.t_s - live_.t_s);
  }
  live_prev_ = b;
}

void Odometry::RepropagateLive() {
  live_ = observer_.nav;
  live_has_prev_ = false;
  // Keep the last sample at or before the state time (start of the next sweep's integration).
  while (imu_buffer_.size() >= 2 && imu_buffer_[1].t_s <= observer_.nav.t_s)
    imu_buffer_.pop_front();
  bool first = true;
  for (const ImuSample& s : imu_buffer_) {
    if (s.t_s <= observer_.nav.t_s) {
      const Eigen::Vector3d w =
          extrinsics_.T_body_imu.linear() * s.gyro_radps - observer_.gyro_bias_radps;
      live_prev_ = ImuToBody(s, extrinsics_.T_body_imu, observer_.gyro_bias_radps,
                             observer_.accel_bias_mps2, Eigen::Vector3d::Zero());
      live_prev_.omega_body_radps = w;
      live_prev_.t_s = observer_.nav.t_s;
      live_has_prev_ = true;
      first = false;
      continue;
    }
    (void)first;
    PropagateLive(s);
  }
}

StampedPose Odometry::LatestPose() const {
  StampedPose p;
  if (!UsesImu()) {
    if (!scan_poses_.empty()) return scan_poses_.back();
    return p;
  }
  p.t_s = live_.t_s;
  p.T_world_body = OutputCorrection() * live_.T_world_body();
  return p;
}

// ---------------------------------------------------------------------------------------------
// GNSS callback (Algorithm 1, lines 23-27): status check, projection, health check.

double Odometry::GnssWeight(double sigma_m) const {
  const double r2 = config_.registration_sigma_m * config_.registration_sigma_m;
  return r2 / (r2 + sigma_m * sigma_m);
}

Eigen::Vector3d Odometry::GnssBodyInWorld(const AcceptedFix& f,
                                          const Eigen::Quaterniond& q_world_body) const {
  // Lever arm: p_body = T_W_G p_antenna^G - R_W_R t_body_antenna.
  return WorldFromEnu() * f.p_enu_antenna - q_world_body * extrinsics_.T_body_antenna.translation();
}

bool Odometry::LosesGnssTrack() {
  // Mode gnss has nothing but the IMU through an outage: once the prediction has left d_G, every
  // fix fails Eq. (5) for ever. After kLostFixes consecutive such fixes the estimate is lost and
  // restarts from the fixes (ProcessGnssOnly).
  constexpr int kLostFixes = 10;
  return !UsesLidar() && ++health_streak_ >= kLostFixes;
}

void Odometry::AddGnss(const GnssFix& f) {
  if (!UsesGnss()) return;  // lio/lo never read GNSS
  ++gnss_counts_.received;
  if (!(f.t_s > last_gnss_t_s_)) {
    ++faults_.out_of_order_gnss;
    scan_out_of_order_ = true;
    return;
  }
  last_gnss_t_s_ = f.t_s;
  auto reject = [&](GnssReject r) {
    ++scan_gnss_rejected_;
    scan_gnss_reject_ = r;
    state_.gnss_healthy = false;
  };
  // Sec. 2.1 (3): status and satellites.
  const GnssReject status = CheckGnssStatus(f, config_.gnss_min_satellites);
  if (status == GnssReject::kNoFix) {
    ++gnss_counts_.rejected_no_fix;
    return reject(status);
  }
  if (status == GnssReject::kFewSatellites) {
    ++gnss_counts_.rejected_few_satellites;
    return reject(status);
  }
  if (!state_.initialized) {
    ++gnss_counts_.rejected_not_aligned;
    return reject(GnssReject::kNotAligned);
  }
  AcceptedFix a;
  a.t_s = f.t_s;
  a.status = f.status;
  a.sigma_m = GnssSigma(config_, f);
  // Eq. (3): the projection's central meridian is the first usable fix's longitude.
  if (!projection_) projection_.emplace(f.lat_deg, f.lon_deg, f.alt_m);
  a.p_enu_antenna = projection_->Forward(f.lat_deg, f.lon_deg, f.alt_m);

  // Predicted body pose at the fix time: the IMU-rate state (extrapolated by its velocity).
  Eigen::Vector3d p_pred = live_.p_world_body + live_.v_world_body * (f.t_s - live_.t_s);
  const Eigen::Vector3d p_pred_antenna =
      p_pred + live_.q_world_body * extrinsics_.T_body_antenna.translation();

  if (!alignment_.has_translation()) {
    // Eq. (4): the first precise-enough fix is the origin of T_W_G.
    if (a.sigma_m > 3.0 * config_.gnss_sigma_float_m) {
      ++gnss_counts_.rejected_not_aligned;
      return reject(GnssReject::kNotAligned);
    }
    first_fix_world_antenna_ = p_pred_antenna;
    first_fix_enu_ = a.p_enu_antenna;
  } else if (!alignment_.has_yaw()) {
    // Before the yaw is known only distances can be compared: the track lengths from the origin
    // fix must agree to within d_G (Eq. 5 on the rotation-invariant part).
    const double d_g = (a.p_enu_antenna - first_fix_enu_).norm();
    const double d_w = (p_pred_antenna - first_fix_world_antenna_).norm();
    const bool healthy = std::abs(d_g - d_w) < config_.gnss_health_distance_m;
    if (!healthy && LosesGnssTrack()) gnss_lost_ = true;
    if (!healthy && !gnss_lost_) {
      ++gnss_counts_.rejected_health;
      ++faults_.gnss_jumps;
      scan_gnss_jump_ = true;
      return reject(GnssReject::kHealthDistance);
    }
  } else {
    // Eq. (5): health check against the predicted position (in W: through the filter's
    // correction of the odometry frame, identity without it).
    const Eigen::Isometry3d C = OutputCorrection();
    const Eigen::Vector3d p_gnss =
        GnssBodyInWorld(a, Eigen::Quaterniond(C.linear()) * live_.q_world_body);
    double d2 = 0.0;
    const bool healthy = GnssHealthy(p_gnss, C * p_pred, config_.gnss_health_distance_m, &d2);
    if (!healthy && LosesGnssTrack()) gnss_lost_ = true;
    if (!healthy && !gnss_lost_) {
      ++gnss_counts_.rejected_health;
      ++faults_.gnss_jumps;
      scan_gnss_jump_ = true;
      return reject(GnssReject::kHealthDistance);
    }
  }
  health_streak_ = 0;
  ++gnss_counts_.accepted;
  ++scan_gnss_accepted_;
  state_.gnss_healthy = true;
  fixes_.push_back(a);
  while (fixes_.size() > 64) fixes_.pop_front();
}

// ---------------------------------------------------------------------------------------------
// LiDAR callback (Algorithm 1, lines 1-17).

void Odometry::AddScan(const PointCloud& c) {
  const double t_end = ScanEnd(c);
  if (!UsesImu()) {
    ProcessScan(c, t_end);
    return;
  }
  // A sweep that ended before the state time while no sweep was processed yet was recorded
  // during the static calibration and handed over just after the IMU sample that finished it
  // (sweep end 2.9999 s, calibration done at 3.0 s): it is before initialisation, not out of
  // order (it was counted as out of order in every simulated run).
  const bool first_sweep = last_scan_end_s_ < -1e299 && !pending_scan_;
  if (!state_.initialized || (first_sweep && t_end < observer_.nav.t_s)) {
    ++faults_.scans_before_init;
    return;
  }
  if (pending_scan_) {
    PointCloud p = std::move(*pending_scan_);
    pending_scan_.reset();
    ProcessScan(p, pending_end_s_);
  }
  if (last_imu_t_s_ >= t_end) {
    ProcessScan(c, t_end);
  } else {
    pending_scan_ = c;
    pending_end_s_ = t_end;
  }
}

void Odometry::Flush() {
  if (!pending_scan_) return;
  PointCloud p = std::move(*pending_scan_);
  pending_scan_.reset();
  ProcessScan(p, pending_end_s_);
}

// IMU plausibility (beyond the paper). The horizontal acceleration of a ground vehicle is
// bounded by tyre-ground friction, mu g with mu < 1 on soil and grass (traction coefficients of
// agricultural tyres: ASABE D497; Wismer & Luth 1974), and over a 0.1 s sweep vibration and bumps
// average out, while a shock or glitch of the accelerometer does not: a 5 g, 50 ms spike says
// the vehicle gained 2.5 m/s. The observer of Eq. (13) would remove such an error at about
// dt+ gamma4 ~ 1.1 per metre and second, ~10 scans, by which time the prediction has left ICP's
// basin and the estimate follows the wrong trees. So a sweep whose IMU-integrated horizontal
// velocity change exceeds imu_max_horizontal_accel_mps2 * dt is predicted with the velocity held
// (gyro kept, accelerometer ignored), the bias left alone, and counted as imu_inconsistent.
bool Odometry::ImplausibleVelocityChange(const NavState& start, const NavState& end) const {
  const double dt = end.t_s - start.t_s;
  if (!(dt > 0.0)) return false;
  const Eigen::Vector3d up = -gravity_world_mps2_.normalized();
  Eigen::Vector3d dv = end.v_world_body - start.v_world_body;
  dv -= up * up.dot(dv);
  return dv.norm() > config_.imu_max_horizontal_accel_mps2 * dt;
}

void Odometry::BuildImuTrajectory(const NavState& start,
                                  double t_end_s,
                                  ImuTrajectory* traj,
                                  bool hold_velocity) const {
  // Algorithm 1 lines 3-6: integrate every IMU interval from the state time to the scan end.
  traj->Clear();
  const Eigen::Matrix3d R = extrinsics_.T_body_imu.linear();
  NavState x = start;
  bool have_prev = false;
  BodyImu prev;
  Eigen::Vector3d prev_w = Eigen::Vector3d::Zero();
  double prev_t = start.t_s;
  for (const ImuSample& s : imu_buffer_) {
    const Eigen::Vector3d w = R * s.gyro_radps - observer_.gyro_bias_radps;
    Eigen::Vector3d alpha = Eigen::Vector3d::Zero();
    if (have_prev && s.t_s > prev_t) alpha = (w - prev_w) / (s.t_s - prev_t);
    BodyImu b = ImuToBody(s, extrinsics_.T_body_imu, observer_.gyro_bias_radps,
                          observer_.accel_bias_mps2, alpha);
    // The specific force that cancels gravity: zero acceleration in W (ImplausibleVelocityChange).
    if (hold_velocity) b.accel_body_mps2 = -(x.q_world_body.conjugate() * gravity_world_mps2_);
    prev_w = w;
    prev_t = s.t_s;
    if (s.t_s <= start.t_s) {
      prev = b;
      prev.t_s = start.t_s;
      have_prev = true;
      continue;
    }
    if (!have_prev) {
      prev = b;
      prev.t_s = start.t_s;
      have_prev = true;
    }
    const ImuSegment seg = MakeSegment(x, prev, b, gravity_world_mps2_);
    traj->Add(seg);
    x = Evaluate(seg, b.t_s - x.t_s);
    prev = b;
    if (s.t_s >= t_end_s) break;
  }
  // Beyond the last sample: constant acceleration and rate (no jerk extrapolation).
  if (have_prev) {
    ImuSegment tail = MakeSegment(x, prev, prev, gravity_world_mps2_);
    traj->Add(tail);
  } else {
    ImuSegment tail;
    tail.start = x;
    traj->Add(tail);
  }
}

void Odometry::BuildConstantVelocityTrajectory(double t_end_s, ImuTrajectory* traj) const {
  // Mode lo (KISS-ICP): the last scan-to-scan motion, as a constant body twist.
  traj->Clear();
  ImuSegment seg;
  if (lo_history_.empty()) {
    seg.start.t_s = t_end_s;
    traj->Add(seg);
    return;
  }
  const StampedPose& last = lo_history_.back();
  seg.start.t_s = last.t_s;
  seg.start.p_world_body = last.T_world_body.translation();
  seg.start.q_world_body = Eigen::Quaterniond(last.T_world_body.linear());
  if (lo_history_.size() >= 2) {
    const StampedPose& before = lo_history_[lo_history_.size() - 2];
    const double dt = last.t_s - before.t_s;
    if (dt > 1e-6) {
      seg.start.v_world_body =
          (last.T_world_body.translation() - before.T_world_body.translation()) / dt;
      const Eigen::AngleAxisd aa(before.T_world_body.linear().transpose() *
                                 last.T_world_body.linear());
      seg.omega_body_radps = aa.axis() * aa.angle() / dt;
    }
  }
  traj->Add(seg);
}

void Odometry::ProcessScan(const PointCloud& cloud, double t_end) {
  const auto t0 = Clock::now();
  ScanRecord rec;
  rec.t_start_s = cloud.t_start_s;
  rec.points_in = cloud.size();
  if (cloud.time_offset_s.size() != cloud.size() && !cloud.empty()) {
    rec.faults |= kFaultMalformedScan;
    ++faults_.malformed_scans;
  }
  rec.t_end_s = t_end;
  if (scan_imu_gap_) rec.faults |= kFaultImuGap;
  if (scan_gnss_jump_) rec.faults |= kFaultGnssJump;
  if (scan_out_of_order_) rec.faults |= kFaultOutOfOrder;
  rec.gnss_accepted = scan_gnss_accepted_;
  rec.gnss_rejected = scan_gnss_rejected_;
  rec.gnss_last_reject = scan_gnss_reject_;
  scan_gnss_accepted_ = scan_gnss_rejected_ = 0;
  scan_gnss_reject_ = GnssReject::kNone;
  scan_imu_gap_ = scan_gnss_jump_ = scan_out_of_order_ = false;

  const double t_prev =
      UsesImu() ? observer_.nav.t_s : (lo_history_.empty() ? t_end : lo_history_.back().t_s);
  // A scan ending exactly at the state time (the IMU sample that finished the static
  // calibration, or the last sample a scan waited for) has nothing to integrate but is in order:
  // only a scan ending before the state, or not after the previous scan, is out of order.
  if (t_end <= last_scan_end_s_ || (UsesImu() && t_end < t_prev)) {
    ++faults_.out_of_order_scans;
    rec.faults |= kFaultOutOfOrder;
    last_record_ = rec;
    records_.push_back(rec);
    return;
  }
  // Sweeps come back to back, one sweep period apart: a start more than 1.5 periods after the
  // previous start means sweeps were lost (a blackout, dropped messages). The period is the
  // longer of this and the previous sweep's time span (a sweep with a blocked sector at its end,
  // or an empty one, spans less). Counted; the IMU trajectory bridges the gap (lo extrapolates).
  const double span = std::max(t_end - cloud.t_start_s, last_scan_span_s_);
  if (last_scan_start_s_ > -1e299 && span > 0.0 &&
      cloud.t_start_s - last_scan_start_s_ > 1.5 * span) {
    ++faults_.lidar_gaps;
    rec.faults |= kFaultLidarGap;
  }
  last_scan_start_s_ = cloud.t_start_s;
  last_scan_span_s_ = t_end - cloud.t_start_s;
  last_scan_end_s_ = t_end;
  if (!UsesLidar()) {
    ProcessGnssOnly(t_prev, t_end, t0, &rec);
    return;
  }

  // -- Sec. 2.1 (1): finite points, range limits, 1 m^3 self box; map-resolution subsampling.
  const float min_sq = static_cast<float>(config_.min_range_m * config_.min_range_m);
  const float max_sq = static_cast<float>(config_.max_range_m * config_.max_range_m);
  const float half_box = static_cast<float>(0.5 * config_.self_box_m);
  idx_filtered_.clear();
  long nan_points = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points_lidar[i];
    const float r2 = p.squaredNorm();
    if (!(r2 >= min_sq && r2 <= max_sq)) {
      // A NaN or infinite coordinate makes r2 NaN or infinite.
      if (!std::isfinite(r2)) ++nan_points;
      continue;
    }
    if (std::abs(p.x()) < half_box && std::abs(p.y()) < half_box && std::abs(p.z()) < half_box)
      continue;
    idx_filtered_.push_back(static_cast<std::uint32_t>(i));
  }
  if (nan_points > 0) {
    rec.faults |= kFaultNanPoints;
    ++faults_.scans_with_nan;
    faults_.nan_points += nan_points;
  }
  rec.points_after_filter = idx_filtered_.size();
  // KISS-ICP: the map takes the scan at 0.5 v, registration uses 1.5 v. Both are done before
  // deskewing (in L): the sweep's distortion (< 0.1 m) barely changes which point a voxel keeps,
  // and only the kept points are then deskewed.
  VoxelSubsample(cloud.points_lidar, idx_filtered_, 0.5 * config_.voxel_size_m, &voxel_set_,
                 &idx_map_, &cloud.ring);
  rec.points_map = idx_map_.size();
  const auto t1 = Clock::now();
  rec.times.preprocess_ms = Ms(t0, t1);

  // -- Sec. 2.3: the sweep's continuous-time trajectory (Eq. 6) and the GNSS prior (Eq. 7).
  bool hold_velocity = false;
  if (UsesImu()) {
    BuildImuTrajectory(observer_.nav, t_end, &trajectory_);
    hold_velocity = ImplausibleVelocityChange(observer_.nav, trajectory_.At(t_end));
    if (hold_velocity) {
      BuildImuTrajectory(observer_.nav, t_end, &trajectory_, true);
      rec.faults |= kFaultImuInconsistent;
      ++faults_.imu_inconsistent;
    }
  } else {
    BuildConstantVelocityTrajectory(t_end, &trajectory_);
  }
  NavState prior_end = trajectory_.At(t_end);
  const AcceptedFix* fix =
      UsesGnss() && !FiltersGnss() && alignment_.has_yaw() ? LatestFix(t_prev, t_end) : nullptr;
  std::optional<Eigen::Vector3d> gnss_end;  // GNSS body position in W carried to the scan end
  double gnss_w = 0.0;
  if (fix != nullptr) {
    const NavState at_fix = trajectory_.At(fix->t_s);
    const Eigen::Vector3d g = GnssBodyInWorld(*fix, at_fix.q_world_body);
    gnss_w = GnssWeight(fix->sigma_m);
    if (t_end - fix->t_s <= config_.gnss_sync_s) {
      // Eq. (7): p_i += kappa (p_i^G - p_i), v_i += kappa (v_i^G - v_i) at the synchronised fix,
      // applied to the whole sweep (kappa = w, see the file header).
      NavState start = observer_.nav;
      start.p_world_body += gnss_w * (g - at_fix.p_world_body);
      if (config_.gnss_velocity_kappa > 0.0 && fixes_.size() >= 2) {
        // Eq. (8): v^G = (p_i^G - p_{i-1}^G) / dt over the previous accepted fix.
        const AcceptedFix* older = nullptr;
        for (const AcceptedFix& f : fixes_) {
          if (f.t_s < fix->t_s - 1e-6) older = &f;
        }
        if (older != nullptr) {
          const Eigen::Vector3d v_g = alignment_.T_world_enu().linear() *
                                      (fix->p_enu_antenna - older->p_enu_antenna) /
                                      (fix->t_s - older->t_s);
          start.v_world_body += config_.gnss_velocity_kappa * gnss_w * (v_g - at_fix.v_world_body);
        }
      }
      BuildImuTrajectory(start, t_end, &trajectory_, hold_velocity);
      prior_end = trajectory_.At(t_end);
    }
    gnss_end = g + (prior_end.p_world_body - trajectory_.At(fix->t_s).p_world_body);
  }
  const Eigen::Isometry3d T_prior = prior_end.T_world_body();

  // -- Algorithm 1 lines 7-10 / Eq. (7): per-point poses, one per deskew time bin.
  const std::size_t n_map = idx_map_.size();
  DeskewPoints(trajectory_, cloud, idx_map_, extrinsics_.T_body_lidar, t_end, config_.deskew_bin_s,
               &bin_poses_, &deskewed_world_);
  const auto t2 = Clock::now();
  rec.times.deskew_ms = Ms(t1, t2);

  // -- Registration-resolution subsample (1.5 v) of the deskewed scan.
  idx_reg_.resize(0);
  std::vector<std::uint32_t>& all = idx_filtered_;  // reused as 0..n_map-1
  all.resize(n_map);
  for (std::size_t k = 0; k < n_map; ++k) all[k] = static_cast<std::uint32_t>(k);
  VoxelSubsample(deskewed_world_, all, 1.5 * config_.voxel_size_m, &voxel_set_reg_, &idx_reg_);
  source_world_.resize(idx_reg_.size());
  for (std::size_t k = 0; k < idx_reg_.size(); ++k) source_world_[k] = deskewed_world_[idx_reg_[k]];
  rec.points_registration = source_world_.size();
  // Ground points of the registration set and their normals (fusion/ground.h).
  if (config_.ground_plane_residual) {
    const Eigen::Vector3f lidar_world =
        (T_prior * extrinsics_.T_body_lidar).translation().cast<float>();
    const Eigen::Vector3f body_up = T_prior.linear().col(2).cast<float>();
    ground_.Estimate(deskewed_world_, lidar_world, body_up,
                     static_cast<float>(config_.max_range_m));
    source_normals_.resize(source_world_.size());
    for (std::size_t k = 0; k < source_world_.size(); ++k)
      source_normals_[k] = ground_.NormalAt(source_world_[k]);
  }
  const auto t3 = Clock::now();
  rec.times.subsample_ms = Ms(t2, t3);

  // -- Sec. 2.4: scan-to-map ICP with the adaptive threshold (Eqs. 9-12).
  Eigen::Isometry3d T_reg = T_prior;
  const bool empty = n_map < static_cast<std::size_t>(config_.min_correspondences);
  if (empty) {
    rec.faults |= kFaultEmptyScan;
    ++faults_.empty_scans;
  }
  bool registered = false;
  rec.tau_m = threshold_.Tau();
  rec.delta_p_m = threshold_.DeltaP();
  if (!empty && map_has_data_) {
    const IcpResult icp =
        AlignPointsToMap(source_world_, map_, rec.tau_m, icp_config_, Eigen::Isometry3d::Identity(),
                         config_.ground_plane_residual ? &source_normals_ : nullptr);
    rec.correspondences = icp.correspondences;
    rec.ground_correspondences = icp.ground_correspondences;
    rec.icp_iterations = icp.iterations;
    if (icp.ok) {
      registered = true;
      T_reg = icp.T_correction * T_prior;
      if (FiltersGnss()) {
        // Registration covariance about the sensor (fusion/registration.h), eps = (1 cm)^2: the
        // range precision class of the presets' LiDARs (RS-Ruby Plus +-3 cm, OS1 +-1.5-5 cm), so
        // a perfectly flat voxel does not claim unbounded information.
        StoreRegistrationCovariance(
            RegistrationCovariance(source_world_, map_, icp.T_correction, rec.tau_m,
                                   (T_reg * extrinsics_.T_body_lidar).translation(), 1e-4,
                                   config_.parallel),
            &rec);
      }
      // Model deviation between the IMU/GNSS prediction and the registration feeds tau.
      threshold_.Update(T_prior.inverse() * T_reg);
    } else {
      rec.faults |= kFaultRegistration;
      ++faults_.registration_failures;
    }
  }
  const auto t4 = Clock::now();
  rec.times.icp_ms = Ms(t3, t4);

  // -- Sec. 2.5: registration check against GNSS (rho), and the GNSS-weighted observer input.
  Eigen::Isometry3d T_meas = T_reg;
  const double dt_plus = t_end - t_prev;
  if (gnss_end) {
    const bool precise = fix->sigma_m <= config_.registration_check_m / 3.0;
    if (precise && prev_gnss_body_world_ && prev_meas_position_ && registered) {
      const Eigen::Vector3d d_reg = T_reg.translation() - *prev_meas_position_;
      const Eigen::Vector3d d_gnss = *gnss_end - *prev_gnss_body_world_;
      if (RegistrationDisagreesWithGnss(d_reg, d_gnss, config_.registration_check_m)) {
        // The GNSS translation with the registration's rotation.
        T_meas.translation() = *prev_meas_position_ + d_gnss;
        rec.rho_fallback = true;
        ++gnss_counts_.rho_fallbacks;
      }
    }
    T_meas.translation() = (1.0 - gnss_w) * T_meas.translation() + gnss_w * *gnss_end;
    rec.gnss_used = true;
    rec.gnss_weight = gnss_w;
    ++gnss_counts_.used;
    if (precise) {
      prev_gnss_body_world_ = *gnss_end;
    } else {
      prev_gnss_body_world_.reset();
    }
  } else {
    prev_gnss_body_world_.reset();
  }
  prev_meas_position_ = T_meas.translation();

  // -- Eq. (13): hierarchical observer (lo: the registration is the state).
  if (UsesImu()) {
    observer_.nav = prior_end;
    if (registered || rec.gnss_used) ObserverUpdate(gains_, T_meas, dt_plus, &observer_);
  } else {
    observer_.nav.t_s = t_end;
    observer_.nav.p_world_body = T_meas.translation();
    observer_.nav.q_world_body = Eigen::Quaterniond(T_meas.linear());
    observer_.nav.v_world_body = prior_end.v_world_body;
    lo_history_.push_back({t_end, T_meas});
    if (lo_history_.size() > 2) lo_history_.erase(lo_history_.begin());
    if (lo_history_.size() == 2 && dt_plus > 1e-6) {
      observer_.nav.v_world_body =
          (lo_history_[1].T_world_body.translation() - lo_history_[0].T_world_body.translation()) /
          dt_plus;
    }
  }

  // -- Algorithm 1 lines 14-15: keyframes, and the submap S^W built from them. In glio/lio only
  // keyframe scans enter the local voxel map (with `map_every_scan` every scan does); mode lo is
  // KISS-ICP and always adds every scan. Against keyframes d_G apart, errors do not accumulate
  // between keyframes. (With the paper's pure point-to-point residual the standstill keyframe's
  // ground rings held the estimate at the start; the ground residuals of registration.h remove
  // that bias.)
  bool keyframe = false;
  if (!empty) {
    const Eigen::Isometry3d correction = T_meas * T_prior.inverse();
    const Eigen::Matrix3f Rc = correction.linear().cast<float>();
    const Eigen::Vector3f tc = correction.translation().cast<float>();
    for (Eigen::Vector3f& p : deskewed_world_) p = Rc * p + tc;
    keyframe = keyframes_.IsKeyframe(T_meas, config_.keyframe_distance_m,
                                     config_.keyframe_rotation_deg * glio::units::kPi / 180.0);
    if (keyframe || config_.map_every_scan || !UsesImu() || !map_has_data_) {
      map_.AddPoints(deskewed_world_);
      map_has_data_ = true;
    }
    const Eigen::Vector3d here = T_meas.translation();
    if ((here - last_prune_position_).norm() > 2.0) {
      // KISS-ICP: voxels beyond r_max are dropped (bounded memory).
      map_.RemoveFar(here.cast<float>(), static_cast<float>(config_.max_range_m));
      // Submap from nearby keyframes: a keyframe's points return to the local map when the
      // robot comes back within range.
      for (Keyframe& k : keyframes_.keyframes()) {
        if (!UsesImu()) break;  // lo: KISS-ICP's map is the recent scans only
        const double d = (k.T_world_body.translation() - here).norm();
        if (k.in_local_map && d > config_.max_range_m) k.in_local_map = false;
        if (!k.in_local_map && d < 0.5 * config_.max_range_m) {
          map_.AddPoints(k.points_world);
          k.in_local_map = true;
        }
      }
      last_prune_position_ = here;
    }
    if (keyframe) {
      Keyframe k;
      k.t_s = t_end;
      k.T_world_body = T_meas;
      k.points_world = deskewed_world_;
      keyframes_.Add(std::move(k));
      rec.keyframe_added = true;
    }
  }

  // -- T_W_G: translation and yaw from the tracks (beyond the paper), using this sweep's
  // registered trajectory at the fix times; with gnss_fusion: filter, the filter (drift at a
  // keyframe, then the sweep's fixes) once the tracks gave a first T_W_G.
  if (UsesGnss()) {
    const Eigen::Isometry3d correction = T_meas * T_prior.inverse();
    if (FiltersGnss()) {
      if (!registered) {
        // No registration: the sweep followed the IMU prediction. Its drift is bounded here by a
        // tenth of the sweep's motion (an assumption: a bias-corrected IMU predicts 0.1 s of
        // ground-vehicle motion far better than that).
        Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Zero();
        const NavState start = trajectory_.At(t_prev);
        const double d = (prior_end.p_world_body - start.p_world_body).norm();
        const double yaw =
            Eigen::AngleAxisd(prior_end.q_world_body * start.q_world_body.conjugate()).angle();
        cov.topLeftCorner<3, 3>().diagonal().setConstant(0.01 * d * d);
        cov(5, 5) = 0.01 * yaw * yaw;
        StoreRegistrationCovariance(cov, nullptr);
      }
      UpdateGnssFilter(correction, t_prev, t_end, keyframe || !registered,
                       (T_meas * extrinsics_.T_body_lidar).translation(), &rec);
    } else {
      AddAlignmentPairs(correction, t_prev, t_end);
    }
    while (!fixes_.empty() && fixes_.front().t_s < t_end - 1.0) fixes_.pop_front();
  }
  PublishScan(t_end, registered, t0, t4, &rec);
}

void Odometry::StoreRegistrationCovariance(const Eigen::Matrix<double, 6, 6>& cov,
                                           ScanRecord* rec) {
  reg_cov_ = cov;
  const double floor2 = config_.registration_drift_floor_m * config_.registration_drift_floor_m;
  reg_cov_.topLeftCorner<3, 3>().diagonal().array() += floor2;
  if (rec == nullptr) return;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(reg_cov_.topLeftCorner<3, 3>());
  rec->reg_sigma_min_m = std::sqrt(std::max(0.0, es.eigenvalues()(0)));
  rec->reg_sigma_max_m = std::sqrt(std::max(0.0, es.eigenvalues()(2)));
  rec->reg_sigma_yaw_deg = std::sqrt(std::max(0.0, reg_cov_(5, 5))) * 180.0 / glio::units::kPi;
}

void Odometry::PublishScan(
    double t_end, bool registered, Clock::time_point t0, Clock::time_point t4, ScanRecord* rec) {
  const Eigen::Isometry3d C = OutputCorrection();
  state_.t_s = t_end;
  state_.T_world_body = C * observer_.nav.T_world_body();
  state_.v_world_body_mps = C.linear() * observer_.nav.v_world_body;
  state_.accel_bias_mps2 = observer_.accel_bias_mps2;
  state_.gyro_bias_radps = observer_.gyro_bias_radps;
  state_.T_world_enu = WorldFromEnu();
  state_.gnss_origin_set = alignment_.has_translation();
  state_.gnss_yaw_known = alignment_.has_yaw();
  state_.registration_ok = registered;
  state_.initialized = true;
  state_.degraded = (UsesLidar() && !registered) || rec->faults != 0;
  scan_poses_.push_back({t_end, state_.T_world_body});
  if (UsesImu()) RepropagateLive();
  const auto t5 = Clock::now();
  rec->times.map_ms = Ms(t4, t5);
  rec->times.total_ms = Ms(t0, t5);
  rec->local_map_bytes = map_.MemoryBytes();
  rec->keyframe_map_bytes = keyframes_.MemoryBytes();
  rec->keyframes = keyframes_.keyframes().size();
  last_record_ = *rec;
  records_.push_back(*rec);
}

const Odometry::AcceptedFix* Odometry::LatestFix(double t_prev, double t_end) const {
  const AcceptedFix* fix = nullptr;
  for (const AcceptedFix& f : fixes_) {
    if (f.t_s > t_prev - 0.05 && f.t_s <= t_end + 1e-9 && (fix == nullptr || f.t_s > fix->t_s))
      fix = &f;
  }
  return fix;
}

void Odometry::AddAlignmentPairs(const Eigen::Isometry3d& correction, double t_prev, double t_end) {
  for (const AcceptedFix& f : fixes_) {
    if (!InSweep(f, t_prev, t_end)) continue;
    const Eigen::Isometry3d T_wb = correction * trajectory_.At(f.t_s).T_world_body();
    Eigen::Vector3d p_ant = T_wb * extrinsics_.T_body_antenna.translation();
    if (!UsesLidar() || (FiltersGnss() && config_.gnss_odometry_yaw_sigma_deg > 0.0)) {
      // The antenna track dead-reckoned along the body's heading (x forward) with the fixes' step
      // lengths, valid for a vehicle driving forwards. Mode gnss has no other track. For the
      // filter (with gnss_odometry_yaw_sigma_deg > 0) it gives T_W_G in the body's frame rather
      // than the odometry track's: a LiDAR-body yaw calibration error turns the registered track
      // but not the heading (field preset: 0.5 deg turned the track 0.57 deg, 1 m of lateral
      // error over 100 m), and the filter's odometry yaw takes the difference.
      // A step is taken once the fix moved kDrStepM: the white noise of the fixes lengthens a
      // step by about sigma^2 / (2 step), under 1 % for float fixes over a metre.
      constexpr double kDrStepM = 1.0;
      if (!dr_started_) {
        dr_world_ = p_ant;
        dr_prev_enu_ = f.p_enu_antenna;
        dr_started_ = true;
      } else {
        const double step = (f.p_enu_antenna - dr_prev_enu_).head<2>().norm();
        if (step < kDrStepM) continue;
        Eigen::Vector3d heading = T_wb.linear().col(0);
        heading.z() = 0.0;
        if (heading.norm() > 1e-9) heading.normalize();
        dr_world_ += heading * step;
        dr_world_.z() = p_ant.z();
        dr_prev_enu_ = f.p_enu_antenna;
      }
      p_ant = dr_world_;
    }
    alignment_.AddPair(f.p_enu_antenna, p_ant, f.sigma_m, config_.gnss_yaw_baseline_m,
                       config_.gnss_yaw_freeze_m);
  }
}

void Odometry::UpdateGnssFilter(const Eigen::Isometry3d& correction,
                                double t_prev,
                                double t_end,
                                bool drifted,
                                const Eigen::Vector3d& sensor_odom,
                                ScanRecord* rec) {
  if (!filter_.initialized()) {
    AddAlignmentPairs(correction, t_prev, t_end);
    if (!alignment_.has_yaw()) return;
    // The first T_W_G from the tracks; its uncertainty is that of the fixes it came from, the yaw
    // over the track length (a lateral error sigma at each end of the baseline).
    GnssFilterConfig fc;
    fc.bias_tau_s = {1.0, config_.gnss_bias_tau_single_s, config_.gnss_bias_tau_float_s,
                     config_.gnss_bias_tau_fixed_s};
    fc.bias_fraction = config_.gnss_bias_fraction;
    fc.latency_sigma_s = config_.gnss_latency_sigma_s;
    fc.gate_chi2 = config_.gnss_gate_chi2;
    fc.adaptive_window = config_.gnss_adaptive_window;
    fc.realign_s = config_.gnss_realign_s;
    fc.drift_scale_max = config_.gnss_drift_scale_max;
    fc.alignment_sigma_m = alignment_.sigma_m();
    fc.alignment_sigma_rad =
        std::min(0.5, 2.0 * alignment_.sigma_m() / std::max(1e-3, alignment_.track_length_m()));
    fc.odometry_yaw_sigma_rad = config_.gnss_odometry_yaw_sigma_deg * glio::units::kPi / 180.0;
    filter_ = GnssFilter(fc);
    filter_.Initialize(t_end);
    filter_T_world_enu0_ = alignment_.T_world_enu();
    return;
  }
  const Eigen::Vector3d lever = extrinsics_.T_body_antenna.translation();
  for (const AcceptedFix& f : fixes_) {
    if (!InSweep(f, t_prev, t_end)) continue;
    const NavState at = trajectory_.At(f.t_s);
    const Eigen::Isometry3d T_wb = correction * at.T_world_body();
    const GnssDecision d = filter_.Update(f.t_s, filter_T_world_enu0_ * f.p_enu_antenna,
                                          T_wb * lever, correction.linear() * at.v_world_body,
                                          f.status, f.sigma_m, reg_cov_.topLeftCorner<3, 3>());
    rec->gnss_nis = filter_.last_nis();
    gnss_counts_.realignments = filter_.realignments();
    gnss_counts_.drift_scale_max = std::max(gnss_counts_.drift_scale_max, filter_.drift_scale());
    gnss_counts_.latency_s = filter_.latency_s();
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
  if (drifted) {
    Eigen::Matrix4d q = Eigen::Matrix4d::Zero();
    q.topLeftCorner<3, 3>() = reg_cov_.topLeftCorner<3, 3>();
    q.topRightCorner<3, 1>() = reg_cov_.block<3, 1>(0, 5);
    q.bottomLeftCorner<1, 3>() = reg_cov_.block<1, 3>(5, 0);
    q(3, 3) = reg_cov_(5, 5);
    filter_.AddDrift(q, sensor_odom);
  }
}

std::optional<Eigen::Vector3d> Odometry::GnssOnlyPosition(double t_prev, double t_end) const {
  if (!alignment_.has_yaw()) return std::nullopt;
  const AcceptedFix* fix = LatestFix(t_prev, t_end);
  if (fix == nullptr) return std::nullopt;
  const NavState at_fix = trajectory_.At(fix->t_s);
  const Eigen::Vector3d g = GnssBodyInWorld(*fix, at_fix.q_world_body);
  // Carried to the sweep end by the IMU trajectory.
  return g + (trajectory_.At(t_end).p_world_body - at_fix.p_world_body);
}

void Odometry::ProcessGnssOnly(double t_prev, double t_end, Clock::time_point t0, ScanRecord* rec) {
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
    ObserverUpdate(gains_, T_meas, t_end - t_prev, &observer_);
    rec->gnss_used = true;
    rec->gnss_weight = 1.0;
    ++gnss_counts_.used;
  }
  AddAlignmentPairs(Eigen::Isometry3d::Identity(), t_prev, t_end);
  while (!fixes_.empty() && fixes_.front().t_s < t_end - 1.0) fixes_.pop_front();
  PublishScan(t_end, false, t0, Clock::now(), rec);
}

std::vector<Eigen::Vector3d> Odometry::DeskewedScan() const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(deskewed_world_.size());
  for (const Eigen::Vector3f& p : deskewed_world_) out.push_back(p.cast<double>());
  return out;
}

}  // namespace fusion
