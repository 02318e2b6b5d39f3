// The IMU side of the GLIO odometry (Algorithm 1 lines 3-6 and 18-22): the static calibration,
// the high-rate propagation and the sweep's continuous-time trajectory (Eq. 6), after DLIO.
#include <cmath>

#include "fusion/odometry_impl.h"

namespace fusion {

// ---------------------------------------------------------------------------------------------
// IMU callback (Algorithm 1, lines 18-22).

void Odometry::Impl::AddImu(const ImuSample& s) {
  if (!UsesImu()) return;
  if (!(s.t_s > last_imu_t_s_) || !s.accel_mps2.allFinite() || !s.gyro_radps.allFinite()) {
    ++faults_.out_of_order_imu;
    scan_out_of_order_ = true;
    return;
  }
  const double prev_imu_t_s = last_imu_t_s_;
  if (last_imu_t_s_ > -1e299 && s.t_s - last_imu_t_s_ > config_.imu.max_gap_s) {
    ++faults_.imu_gaps;
    scan_imu_gap_ = true;
    gyro_break_ = true;
  }
  last_imu_t_s_ = s.t_s;
  if (!initialized_) {
    // Sec. 2.1 (2): collect the static period.
    calibration_samples_.push_back(s);
    if (s.t_s - calibration_samples_.front().t_s >= config_.imu.calibration_s)
      FinishCalibration(s.t_s);
    return;
  }
  imu_buffer_.push_back(s);
  if (gyro_.started()) {
    gyro_.Add(s.t_s, extrinsics_.T_body_imu.linear() * s.gyro_radps - calibration_.gyro_bias_radps);
  }
  PropagateLive(s);
  if (level_window_.started()) {
    // The specific force at the body origin (PropagateLive's, lever arm removed) with the
    // calibration's bias, not the observer's: the observer's takes the odometry's tilt in
    // (Eq. 13's b_a follows the position error), which is what the window measures.
    level_window_.Add(
        s.t_s, s.t_s - prev_imu_t_s, live_.q_world_body.toRotationMatrix(),
        live_prev_.accel_body_mps2 + observer_.accel_bias_mps2 - calibration_.accel_bias_mps2);
  }
  if (pending_scan_ && s.t_s >= pending_end_s_) {
    PointCloud c = std::move(*pending_scan_);
    pending_scan_.reset();
    ProcessScan(c, pending_end_s_);
  }
}

void Odometry::Impl::FinishCalibration(double t_s) {
  calibration_ = CalibrateStatic(calibration_samples_, extrinsics_.T_body_imu.linear(),
                                 config_.imu.gravity_mps2);
  calibration_samples_.clear();
  calibration_samples_.shrink_to_fit();
  observer_.nav.t_s = t_s;
  observer_.nav.q_world_body = calibration_.q_world_body;
  observer_.gyro_bias_radps = calibration_.gyro_bias_radps;
  observer_.accel_bias_mps2 = calibration_.accel_bias_mps2;
  initialized_ = true;
  live_ = observer_.nav;
  live_has_prev_ = false;
  if (UsesGyroHeading()) gyro_.Start(t_s, calibration_.q_world_body);
  gyro_start_s_ = t_s;
  gyro_break_ = false;
}

void Odometry::Impl::PropagateLive(const ImuSample& s) {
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

void Odometry::Impl::RepropagateLive() {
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
// IMU plausibility (beyond the paper). The horizontal acceleration of a ground vehicle is
// bounded by tyre-ground friction, mu g with mu < 1 on soil and grass (traction coefficients of
// agricultural tyres: ASABE D497; Wismer & Luth 1974), and over a 0.1 s sweep vibration and bumps
// average out, while a shock or glitch of the accelerometer does not: a 5 g, 50 ms spike says
// the vehicle gained 2.5 m/s. The observer of Eq. (13) would remove such an error at about
// dt+ gamma4 ~ 1.1 per metre and second, ~10 scans, by which time the prediction has left ICP's
// basin and the estimate follows the wrong trees. So a sweep whose IMU-integrated horizontal
// velocity change exceeds imu_max_horizontal_accel_mps2 * dt is predicted with the velocity held
// (gyro kept, accelerometer ignored), the bias left alone, and counted as imu_inconsistent.
bool Odometry::Impl::ImplausibleVelocityChange(const NavState& start, const NavState& end) const {
  const double dt = end.t_s - start.t_s;
  if (!(dt > 0.0)) return false;
  const Eigen::Vector3d up = -gravity_world_mps2_.normalized();
  Eigen::Vector3d dv = end.v_world_body - start.v_world_body;
  dv -= up * up.dot(dv);
  return dv.norm() > config_.imu.max_horizontal_accel_mps2 * dt;
}

void Odometry::Impl::BuildImuTrajectory(const NavState& start,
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

void Odometry::Impl::BuildConstantVelocityTrajectory(double t_end_s, ImuTrajectory* traj) const {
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

}  // namespace fusion
