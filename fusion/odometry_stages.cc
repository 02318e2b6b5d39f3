// The LiDAR stages of Odometry::Impl::ProcessScan (Algorithm 1 lines 1-17 of Sun et al., Remote
// Sensing 2024): the sweep's record and order, the point filter (sec. 2.1 (1)), the sweep's
// prediction (sec. 2.3), subsampling and ground, registration (sec. 2.4), the measured pose with
// the rho check (sec. 2.5), the observer (Eq. 13) and the maps. The GNSS stages are in
// odometry_gnss.cc, the IMU trajectory in odometry_imu.cc.
#include <algorithm>
#include <cmath>

#include "common/units.h"
#include "fusion/odometry_impl.h"

namespace fusion {

ScanRecord Odometry::Impl::BeginRecord(const PointCloud& cloud, double t_end) {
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
  return rec;
}

bool Odometry::Impl::CheckSweepOrder(const PointCloud& cloud,
                                     double t_end,
                                     double t_prev,
                                     ScanRecord* rec) {
  // A scan ending exactly at the state time (the IMU sample that finished the static
  // calibration, or the last sample a scan waited for) has nothing to integrate but is in order:
  // only a scan ending before the state, or not after the previous scan, is out of order.
  if (t_end <= last_scan_end_s_ || (UsesImu() && t_end < t_prev)) {
    ++faults_.out_of_order_scans;
    rec->faults |= kFaultOutOfOrder;
    last_record_ = *rec;
    records_.push_back(*rec);
    return false;
  }
  // Sweeps come back to back, one sweep period apart: a start more than 1.5 periods after the
  // previous start means sweeps were lost (a blackout, dropped messages). The period is the
  // longer of this and the previous sweep's time span (a sweep with a blocked sector at its end,
  // or an empty one, spans less). Counted; the IMU trajectory bridges the gap (lo extrapolates).
  const double span = std::max(t_end - cloud.t_start_s, last_scan_span_s_);
  if (last_scan_start_s_ > -1e299 && span > 0.0 &&
      cloud.t_start_s - last_scan_start_s_ > 1.5 * span) {
    ++faults_.lidar_gaps;
    rec->faults |= kFaultLidarGap;
  }
  last_scan_start_s_ = cloud.t_start_s;
  last_scan_span_s_ = t_end - cloud.t_start_s;
  last_scan_end_s_ = t_end;
  return true;
}

void Odometry::Impl::FilterScan(const PointCloud& cloud, ScanRecord* rec) {
  // Sec. 2.1 (1): finite points, range limits, 1 m^3 self box; map-resolution subsampling.
  const float min_sq = static_cast<float>(config_.map.min_range_m * config_.map.min_range_m);
  const float max_sq = static_cast<float>(config_.map.max_range_m * config_.map.max_range_m);
  const float half_box = static_cast<float>(0.5 * config_.map.self_box_m);
  // KISS-ICP: the map takes the scan at 0.5 v, registration uses 1.5 v. Both are done before
  // deskewing (in L): the sweep's distortion (< 0.1 m) barely changes which point a voxel keeps,
  // and only the kept points are then deskewed. The filter feeds the subsampling directly (one
  // pass over the scan; the same kept points as subsampling the filtered list).
  VoxelSubsampler subsampler(0.5 * config_.map.voxel_size_m, &scratch_.voxel_set,
                             &scratch_.idx_map);
  const bool by_ring = cloud.ring.size() == cloud.size();
  std::size_t kept = 0;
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
    ++kept;
    subsampler.Offer(static_cast<std::uint32_t>(i), p, by_ring ? cloud.ring[i] : 0);
  }
  subsampler.Finish();
  if (nan_points > 0) {
    rec->faults |= kFaultNanPoints;
    ++faults_.scans_with_nan;
    faults_.nan_points += nan_points;
  }
  rec->points_after_filter = kept;
  rec->points_map = scratch_.idx_map.size();
}

Odometry::Impl::SweepPrior Odometry::Impl::PredictSweep(double t_prev,
                                                        double t_end,
                                                        ScanRecord* rec) {
  // Sec. 2.3: the sweep's continuous-time trajectory (Eq. 6) and the GNSS prior (Eq. 7).
  bool hold_velocity = false;
  if (UsesImu()) {
    BuildImuTrajectory(observer_.nav, t_end, &trajectory_);
    hold_velocity = ImplausibleVelocityChange(observer_.nav, trajectory_.At(t_end));
    if (hold_velocity) {
      BuildImuTrajectory(observer_.nav, t_end, &trajectory_, true);
      rec->faults |= kFaultImuInconsistent;
      ++faults_.imu_inconsistent;
    }
  } else {
    BuildConstantVelocityTrajectory(t_end, &trajectory_);
  }
  SweepPrior prior;
  prior.end = trajectory_.At(t_end);
  prior.fix =
      UsesGnss() && !FiltersGnss() && alignment_.has_yaw() ? LatestFix(t_prev, t_end) : nullptr;
  if (prior.fix != nullptr) ApplyGnssPrior(t_end, hold_velocity, &prior);  // Eq. (7)
  prior.T_world_body = prior.end.T_world_body();
  return prior;
}

void Odometry::Impl::SubsampleForRegistration(const Eigen::Isometry3d& T_prior, ScanRecord* rec) {
  // -- Registration-resolution subsample (1.5 v) of the deskewed scan.
  VoxelSubsampler subsampler(1.5 * config_.map.voxel_size_m, &scratch_.voxel_set_reg,
                             &scratch_.idx_reg);
  for (std::size_t k = 0; k < deskewed_world_.size(); ++k)
    subsampler.Offer(static_cast<std::uint32_t>(k), deskewed_world_[k], 0);
  subsampler.Finish();
  scratch_.source_world.resize(scratch_.idx_reg.size());
  for (std::size_t k = 0; k < scratch_.idx_reg.size(); ++k)
    scratch_.source_world[k] = deskewed_world_[scratch_.idx_reg[k]];
  rec->points_registration = scratch_.source_world.size();
  // Ground points of the registration set and their normals (fusion/ground.h).
  if (config_.icp.ground_plane_residual) {
    const Eigen::Vector3f lidar_world =
        (T_prior * extrinsics_.T_body_lidar).translation().cast<float>();
    const Eigen::Vector3f body_up = T_prior.linear().col(2).cast<float>();
    ground_.Estimate(deskewed_world_, lidar_world, body_up,
                     static_cast<float>(config_.map.max_range_m));
    scratch_.source_normals.resize(scratch_.source_world.size());
    for (std::size_t k = 0; k < scratch_.source_world.size(); ++k)
      scratch_.source_normals[k] = ground_.NormalOf(scratch_.idx_reg[k], scratch_.source_world[k]);
  }
}

Odometry::Impl::SweepRegistration Odometry::Impl::RegisterScan(const Eigen::Isometry3d& T_prior,
                                                               ScanRecord* rec) {
  // -- Sec. 2.4: scan-to-map ICP with the adaptive threshold (Eqs. 9-12).
  SweepRegistration reg;
  reg.T_world_body = T_prior;
  reg.empty = scratch_.idx_map.size() < static_cast<std::size_t>(config_.icp.min_correspondences);
  if (reg.empty) {
    rec->faults |= kFaultEmptyScan;
    ++faults_.empty_scans;
  }
  rec->tau_m = threshold_.Tau();
  rec->delta_p_m = threshold_.DeltaP();
  if (reg.empty || !map_has_data_) return reg;
  const IcpResult icp = AlignPointsToMap(
      scratch_.source_world, map_, rec->tau_m, config_.icp, Eigen::Isometry3d::Identity(),
      config_.icp.ground_plane_residual ? &scratch_.source_normals : nullptr,
      &scratch_.correspondences);
  rec->correspondences = icp.correspondences;
  rec->ground_correspondences = icp.ground_correspondences;
  rec->icp_iterations = icp.iterations;
  if (!icp.ok) {
    rec->faults |= kFaultRegistration;
    ++faults_.registration_failures;
    return reg;
  }
  reg.registered = true;
  reg.T_world_body = icp.T_correction * T_prior;
  if (FiltersGnss()) {
    // Registration covariance about the sensor (fusion/registration.h), eps = (1 cm)^2: the
    // range precision class of the presets' LiDARs (RS-Ruby Plus +-3 cm, OS1 +-1.5-5 cm), so
    // a perfectly flat voxel does not claim unbounded information.
    StoreRegistrationCovariance(
        RegistrationCovariance(scratch_.source_world, map_, icp.T_correction, rec->tau_m,
                               (reg.T_world_body * extrinsics_.T_body_lidar).translation(), 1e-4,
                               config_.icp.parallel, &scratch_.correspondences),
        rec);
  }
  // Model deviation between the IMU/GNSS prediction and the registration feeds tau.
  threshold_.Update(T_prior.inverse() * reg.T_world_body);
  return reg;
}

Eigen::Isometry3d Odometry::Impl::MeasuredPose(const SweepPrior& prior,
                                               const SweepRegistration& reg,
                                               ScanRecord* rec) {
  // -- Sec. 2.5: registration check against GNSS (rho), and the GNSS-weighted observer input.
  Eigen::Isometry3d T_meas = reg.T_world_body;
  if (prior.gnss_end) {
    const double gnss_w = prior.gnss_weight;
    const bool precise = prior.fix->sigma_m <= config_.gnss.registration_check_m / 3.0;
    if (precise && prev_gnss_body_world_ && prev_meas_position_ && reg.registered) {
      const Eigen::Vector3d d_reg = reg.T_world_body.translation() - *prev_meas_position_;
      const Eigen::Vector3d d_gnss = *prior.gnss_end - *prev_gnss_body_world_;
      if (RegistrationDisagreesWithGnss(d_reg, d_gnss, config_.gnss.registration_check_m)) {
        // The GNSS translation with the registration's rotation.
        T_meas.translation() = *prev_meas_position_ + d_gnss;
        rec->rho_fallback = true;
        ++gnss_counts_.rho_fallbacks;
      }
    }
    T_meas.translation() = (1.0 - gnss_w) * T_meas.translation() + gnss_w * *prior.gnss_end;
    rec->gnss_used = true;
    rec->gnss_weight = gnss_w;
    ++gnss_counts_.used;
    if (precise) {
      prev_gnss_body_world_ = *prior.gnss_end;
    } else {
      prev_gnss_body_world_.reset();
    }
  } else {
    prev_gnss_body_world_.reset();
  }
  prev_meas_position_ = T_meas.translation();
  return T_meas;
}

void Odometry::Impl::UpdateObserver(const SweepPrior& prior,
                                    const Eigen::Isometry3d& T_meas,
                                    double t_end,
                                    double dt_plus,
                                    bool measured) {
  // -- Eq. (13): hierarchical observer (lo: the registration is the state).
  const NavState& prior_end = prior.end;
  if (UsesImu()) {
    observer_.nav = prior_end;
    if (measured) ObserverUpdate(config_.observer, T_meas, dt_plus, &observer_);
    return;
  }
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

bool Odometry::Impl::UpdateMaps(const Eigen::Isometry3d& T_meas,
                                const Eigen::Isometry3d& T_prior,
                                double t_end,
                                ScanRecord* rec) {
  // -- Algorithm 1 lines 14-15: keyframes, and the submap S^W built from them. In glio/lio only
  // keyframe scans enter the local voxel map (with `map_every_scan` every scan does); mode lo is
  // KISS-ICP and always adds every scan. Against keyframes d_G apart, errors do not accumulate
  // between keyframes. (With the paper's pure point-to-point residual the standstill keyframe's
  // ground rings held the estimate at the start; the ground residuals of registration.h remove
  // that bias.)
  const Eigen::Isometry3d correction = T_meas * T_prior.inverse();
  const Eigen::Matrix3f Rc = correction.linear().cast<float>();
  const Eigen::Vector3f tc = correction.translation().cast<float>();
  for (Eigen::Vector3f& p : deskewed_world_) p = Rc * p + tc;
  const bool keyframe =
      keyframes_.IsKeyframe(T_meas, config_.map.keyframe_distance_m,
                            config_.map.keyframe_rotation_deg * glio::units::kPi / 180.0);
  if (keyframe || config_.map.every_scan || !UsesImu() || !map_has_data_) {
    map_.AddPoints(deskewed_world_);
    map_has_data_ = true;
  }
  const Eigen::Vector3d here = T_meas.translation();
  if ((here - last_prune_position_).norm() > 2.0) {
    // KISS-ICP: voxels beyond r_max are dropped (bounded memory).
    map_.RemoveFar(here.cast<float>(), static_cast<float>(config_.map.max_range_m));
    // Submap from nearby keyframes: a keyframe's points return to the local map when the
    // robot comes back within range.
    for (Keyframe& k : keyframes_.keyframes()) {
      if (!UsesImu()) break;  // lo: KISS-ICP's map is the recent scans only
      const double d = (k.T_world_body.translation() - here).norm();
      if (k.in_local_map && d > config_.map.max_range_m) k.in_local_map = false;
      if (!k.in_local_map && d < 0.5 * config_.map.max_range_m) {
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
    rec->keyframe_added = true;
  }
  return keyframe;
}

}  // namespace fusion
