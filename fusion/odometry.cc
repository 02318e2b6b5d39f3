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

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "fusion/deskew.h"
#include "fusion/odometry_impl.h"
#include "fusion/odometry_internal.h"

namespace fusion {
namespace {

// End of a sweep: its start plus the largest point time offset (the start if the offsets do not
// match the points). One pass in float, which vectorises.
double ScanEnd(const PointCloud& c) {
  if (c.time_offset_s.size() != c.size()) return c.t_start_s;
  float max_dt = 0.0f;
  for (float dt : c.time_offset_s) max_dt = std::max(max_dt, dt);
  return c.t_start_s + static_cast<double>(max_dt);
}

// The config, or std::invalid_argument with Validate's first message (it names the key).
const Config& Validated(const Config& config) {
  const std::vector<std::string> errors = Validate(config);
  if (!errors.empty()) throw std::invalid_argument(errors.front());
  return config;
}

}  // namespace

Odometry::Odometry(const Config& config, const Extrinsics& extrinsics)
    : impl_(std::make_unique<Impl>(config, extrinsics)) {}
Odometry::~Odometry() = default;
Odometry::Odometry(Odometry&&) noexcept = default;
Odometry& Odometry::operator=(Odometry&&) noexcept = default;
Odometry::Odometry(const Odometry& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
Odometry& Odometry::operator=(const Odometry& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(*other.impl_);
  return *this;
}

void Odometry::AddImu(const ImuSample& s) { impl_->AddImu(s); }
GnssFixDecision Odometry::AddGnss(const GnssFix& f) { return impl_->AddGnss(f); }
void Odometry::AddScan(const PointCloud& c) { impl_->AddScan(c); }
void Odometry::Flush() { impl_->Flush(); }
StampedPose Odometry::LatestPose() const { return impl_->LatestPose(); }
std::vector<Eigen::Vector3d> Odometry::DeskewedScan() const { return impl_->DeskewedScan(); }
State Odometry::state() const { return impl_->PublicState(); }
const std::vector<StampedPose>& Odometry::ScanPoses() const { return impl_->scan_poses_; }
const ScanRecord& Odometry::LastRecord() const { return impl_->last_record_; }
const std::vector<ScanRecord>& Odometry::Records() const { return impl_->records_; }
const KeyframeMap& Odometry::Keyframes() const { return impl_->keyframes_; }
const VoxelMap& Odometry::LocalMap() const { return impl_->map_; }
const FaultCounters& Odometry::Faults() const { return impl_->faults_; }
const GnssCounters& Odometry::GnssCounts() const { return impl_->gnss_counts_; }
const GnssFilter& Odometry::GnssFilterState() const { return impl_->filter_; }
std::optional<Geodetic> Odometry::GnssOrigin() const { return impl_->gnss_origin_; }
const Config& Odometry::config() const { return impl_->config_; }

Odometry::Impl::Impl(const Config& config, const Extrinsics& extrinsics)
    : config_(Validated(config)),
      extrinsics_(extrinsics),
      gravity_world_mps2_(0.0, 0.0, -config.imu.gravity_mps2),
      map_(config.map.voxel_size_m, config.map.max_points_per_voxel),
      ground_(config.ground),
      threshold_(config.map.max_range_m,
                 config.icp.range_noise_m,
                 config.icp.initial_threshold_m,
                 config.mode == Mode::kLo ? 0.1 : 0.0) {}

Eigen::Isometry3d Odometry::Impl::CorrectedPose(const Eigen::Isometry3d& T_odom_body) const {
  return filter_.initialized() ? filter_.Output(T_odom_body) : T_odom_body;
}

Eigen::Vector3d Odometry::Impl::CorrectedVelocity(const Eigen::Vector3d& v_odom) const {
  return filter_.initialized() ? filter_.OutputVelocity(v_odom) : v_odom;
}

Eigen::Isometry3d Odometry::Impl::WorldFromEnu() const {
  return filter_.initialized() ? filter_.AlignmentCorrection() * filter_T_world_enu0_
                               : alignment_.T_world_enu();
}

State Odometry::Impl::PublicState() const {
  // The observer's state in the output frame: the filter's correction (identity without it)
  // changes only when a sweep is processed, as the observer's state does.
  State s;
  s.t_s = observer_.nav.t_s;
  s.T_world_body = CorrectedPose(observer_.nav.T_world_body());
  s.v_world_body_mps = CorrectedVelocity(observer_.nav.v_world_body);
  s.accel_bias_mps2 = observer_.accel_bias_mps2;
  s.gyro_bias_radps = observer_.gyro_bias_radps;
  s.T_world_enu = WorldFromEnu();
  s.initialized = initialized_;
  s.gnss_origin_set = alignment_.has_translation();
  s.gnss_yaw_known = alignment_.has_yaw();
  s.gnss_healthy = gnss_healthy_;
  s.registration_ok = registration_ok_;
  s.degraded = degraded_;
  return s;
}

StampedPose Odometry::Impl::LatestPose() const {
  StampedPose p;
  if (!UsesImu()) {
    if (!scan_poses_.empty()) return scan_poses_.back();
    return p;
  }
  p.t_s = live_.t_s;
  p.T_world_body = CorrectedPose(live_.T_world_body());
  return p;
}

// ---------------------------------------------------------------------------------------------
// LiDAR callback (Algorithm 1, lines 1-17).

void Odometry::Impl::AddScan(const PointCloud& c) {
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
  if (!initialized_ || (first_sweep && t_end < observer_.nav.t_s)) {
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

void Odometry::Impl::Flush() {
  if (!pending_scan_) return;
  PointCloud p = std::move(*pending_scan_);
  pending_scan_.reset();
  ProcessScan(p, pending_end_s_);
}

// Algorithm 1, lines 1-17: one sweep through the stages of the paper.
void Odometry::Impl::ProcessScan(const PointCloud& cloud, double t_end) {
  const auto t0 = Clock::now();
  ScanRecord rec = BeginRecord(cloud, t_end);
  const double t_prev =
      UsesImu() ? observer_.nav.t_s : (lo_history_.empty() ? t_end : lo_history_.back().t_s);
  if (!CheckSweepOrder(cloud, t_end, t_prev, &rec)) return;
  if (!UsesLidar()) {
    ProcessGnssOnly(t_prev, t_end, t0, &rec);
    return;
  }
  // Sec. 2.1 (1): finite points, range limits, 1 m^3 self box; map-resolution subsampling.
  FilterScan(cloud, &rec);
  const auto t1 = Clock::now();
  rec.times.preprocess_ms = Ms(t0, t1);
  // Sec. 2.3: the sweep's continuous-time trajectory (Eq. 6) and the GNSS prior (Eq. 7).
  const SweepPrior prior = PredictSweep(t_prev, t_end, &rec);
  // Algorithm 1 lines 7-10 / Eq. (7): per-point poses, one per deskew time bin.
  DeskewPoints(trajectory_, cloud, scratch_.idx_map, extrinsics_.T_body_lidar, t_end,
               config_.map.deskew_bin_s, &scratch_.bin_poses, &deskewed_world_);
  const auto t2 = Clock::now();
  rec.times.deskew_ms = Ms(t1, t2);
  // Registration-resolution subsample (1.5 v) and the ground normals (fusion/ground.h).
  SubsampleForRegistration(prior.T_world_body, &rec);
  const auto t3 = Clock::now();
  rec.times.subsample_ms = Ms(t2, t3);
  // Sec. 2.4: scan-to-map ICP with the adaptive threshold (Eqs. 9-12).
  const SweepRegistration reg = RegisterScan(prior.T_world_body, &rec);
  const auto t4 = Clock::now();
  rec.times.icp_ms = Ms(t3, t4);
  // Sec. 2.5: registration check against GNSS (rho), and the GNSS-weighted observer input.
  const Eigen::Isometry3d T_meas = MeasuredPose(prior, reg, &rec);
  // Eq. (13): hierarchical observer (lo: the registration is the state).
  UpdateObserver(prior, T_meas, t_end, t_end - t_prev, reg.registered || rec.gnss_used);
  // Algorithm 1 lines 14-15: keyframes, and the submap S^W built from them.
  const bool keyframe = !reg.empty && UpdateMaps(T_meas, prior.T_world_body, t_end, &rec);
  // T_W_G from the tracks (beyond the paper) or the GNSS filter (gnss_fusion: filter).
  if (UsesGnss()) UpdateWorldFromEnu(prior, reg, T_meas, t_prev, t_end, keyframe, &rec);
  PublishScan(t_end, reg.registered, t0, t4, &rec);
}

void Odometry::Impl::PublishScan(
    double t_end, bool registered, Clock::time_point t0, Clock::time_point t4, ScanRecord* rec) {
  initialized_ = true;
  registration_ok_ = registered;
  degraded_ = (UsesLidar() && !registered) || rec->faults != 0;
  scan_poses_.push_back({t_end, CorrectedPose(observer_.nav.T_world_body())});
  rec->T_world_enu = WorldFromEnu();
  rec->gnss_yaw_known = alignment_.has_yaw();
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

std::vector<Eigen::Vector3d> Odometry::Impl::DeskewedScan() const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(deskewed_world_.size());
  for (const Eigen::Vector3f& p : deskewed_world_) out.push_back(p.cast<double>());
  return out;
}

}  // namespace fusion
