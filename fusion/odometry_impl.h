// The implementation of fusion::Odometry (odometry.h): the estimator's state, the stages of
// ProcessScan (Algorithm 1) and the scratch buffers. Internal to fusion/ (odometry*.cc).
#pragma once

#include <Eigen/Geometry>
#include <chrono>
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "fusion/gnss.h"
#include "fusion/ground.h"
#include "fusion/gyro_heading.h"
#include "fusion/imu.h"
#include "fusion/observer.h"
#include "fusion/odometry.h"
#include "fusion/odometry_internal.h"
#include "fusion/registration.h"

namespace fusion {

struct Odometry::Impl {
  Impl(const Config& config, const Extrinsics& extrinsics);

  void AddImu(const ImuSample& s);
  GnssFixDecision AddGnss(const GnssFix& f);
  void AddScan(const PointCloud& c);
  void Flush();
  StampedPose LatestPose() const;
  // odometry.h's State: derived from the estimator's state on each call, never stored.
  State PublicState() const;
  std::vector<Eigen::Vector3d> DeskewedScan() const;

  struct AcceptedFix {
    double t_s = 0.0;
    Eigen::Vector3d p_enu_antenna = Eigen::Vector3d::Zero();
    double sigma_m = 1.0;
    GnssStatus status = GnssStatus::kNone;
  };
  // The prediction of a sweep (sec. 2.3): its end state and pose after the GNSS prior of
  // Eq. (7), and the fix that prior took (gnss_fusion: paper).
  struct SweepPrior {
    NavState end;
    Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
    const AcceptedFix* fix = nullptr;         // the sweep's latest fix (nullptr: none)
    std::optional<Eigen::Vector3d> gnss_end;  // its body position in W carried to the sweep end
    double gnss_weight = 0.0;                 // its weight in the observer input
  };
  // The outcome of the scan-to-map registration (sec. 2.4).
  struct SweepRegistration {
    Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();  // the prior without one
    bool registered = false;
    bool empty = false;  // fewer map-resolution points than min_correspondences
  };

  bool UsesImu() const { return config_.mode != Mode::kLo; }
  bool UsesGnss() const { return config_.mode == Mode::kGlio || config_.mode == Mode::kGnss; }
  bool UsesLidar() const { return config_.mode != Mode::kGnss; }
  // The GNSS filter's gyro heading reference (gnss_fusion: filter, mode glio): only then is the
  // gyro integrated on its own.
  bool UsesGyroHeading() const { return config_.gnss.gyro_heading && FiltersGnss(); }
  // The GNSS filter's accelerometer levelling reference (gnss_fusion: filter, mode glio).
  bool UsesGravityLevel() const { return config_.gnss.gravity_level && FiltersGnss(); }
  // glio with gnss_fusion: filter: GNSS corrects the output frame only (fusion/gnss_filter.h).
  bool FiltersGnss() const {
    return config_.mode == Mode::kGlio && config_.gnss.fusion == GnssFusion::kFilter;
  }
  // An odometry-frame (O) pose and velocity in W: through the filter's correction (its drift and
  // track yaw, GnssFilter::Output), unchanged without it.
  Eigen::Isometry3d CorrectedPose(const Eigen::Isometry3d& T_odom_body) const;
  Eigen::Vector3d CorrectedVelocity(const Eigen::Vector3d& v_odom) const;
  // ENU -> W as currently estimated.
  Eigen::Isometry3d WorldFromEnu() const;

  // Stages of ProcessScan (odometry_stages.cc, odometry_gnss.cc), in the order of Algorithm 1.
  // The record of a sweep: its times, sizes and the faults and fixes since the previous one.
  ScanRecord BeginRecord(const PointCloud& cloud, double t_end);
  // Out-of-order sweeps (recorded, false) and lost sweeps (kFaultLidarGap).
  bool CheckSweepOrder(const PointCloud& cloud, double t_end, double t_prev, ScanRecord* rec);
  // Sec. 2.1 (1): the filtered scan's map-resolution subsample (idx_map).
  void FilterScan(const PointCloud& cloud, ScanRecord* rec);
  // Sec. 2.3: the sweep's trajectory (Eq. 6, trajectory_) and the GNSS prior (Eq. 7).
  SweepPrior PredictSweep(double t_prev, double t_end, ScanRecord* rec);
  // Eq. (7) with the sweep's latest fix `prior->fix`: the trajectory shifted toward it.
  void ApplyGnssPrior(double t_end, bool hold_velocity, SweepPrior* prior);
  // Registration-resolution subsample (source_world_) and its ground normals (source_normals_).
  void SubsampleForRegistration(const Eigen::Isometry3d& T_prior, ScanRecord* rec);
  // Sec. 2.4, Eqs. (9)-(12): scan-to-map ICP from the prior with the adaptive threshold.
  SweepRegistration RegisterScan(const Eigen::Isometry3d& T_prior, ScanRecord* rec);
  // Sec. 2.5: the observer's measured pose, the rho check against GNSS and the GNSS weighting.
  Eigen::Isometry3d MeasuredPose(const SweepPrior& prior,
                                 const SweepRegistration& reg,
                                 ScanRecord* rec);
  // Eq. (13): the observer (lo: the measured pose is the state).
  void UpdateObserver(const SweepPrior& prior,
                      const Eigen::Isometry3d& T_meas,
                      double t_end,
                      double dt_plus,
                      bool measured);
  // Algorithm 1 lines 14-15: the deskewed scan into W, keyframes and the local map; true if
  // the sweep became a keyframe.
  bool UpdateMaps(const Eigen::Isometry3d& T_meas,
                  const Eigen::Isometry3d& T_prior,
                  double t_end,
                  ScanRecord* rec);
  // T_W_G from the tracks, or with gnss_fusion: filter the GNSS filter; drops old fixes.
  void UpdateWorldFromEnu(const SweepPrior& prior,
                          const SweepRegistration& reg,
                          const Eigen::Isometry3d& T_meas,
                          double t_prev,
                          double t_end,
                          bool keyframe,
                          ScanRecord* rec);

  // gnss_fusion: filter, after registration: drift at a keyframe and the sweep's fixes.
  // `drifted`: a keyframe was added or the sweep did not register (drift from reg_cov_ about
  // `sensor_odom`).
  void UpdateGnssFilter(const Eigen::Isometry3d& correction,
                        double t_prev,
                        double t_end,
                        bool drifted,
                        const Eigen::Vector3d& sensor_odom,
                        ScanRecord* rec);
  // gnss_fusion: filter: the GNSS filter started from the tracks' first T_W_G.
  void StartGnssFilter(double t_end, const Eigen::Vector3d& sensor_odom);
  // The accelerometer levelling reference of the filter (gnss_filter.h, UpdateLevel) at the
  // sweep end; a sweep with a fault restarts its window.
  void UpdateGravityLevel(double t_end, bool faulty, const Eigen::Vector3d& sensor_odom);
  // The gyro heading reference of the filter (gnss_filter.h, UpdateHeading) at the sweep end.
  void UpdateGyroHeading(double t_end,
                         bool drifted,
                         bool faulty,
                         const Eigen::Matrix3d& R_odom_body);
  // reg_cov_ from a registration covariance about the sensor, floored; the record's registration
  // sigmas (if given).
  void StoreRegistrationCovariance(const Eigen::Matrix<double, 6, 6>& cov, ScanRecord* rec);
  // Mode gnss: a sweep without LiDAR processing.
  void ProcessGnssOnly(double t_prev,
                       double t_end,
                       std::chrono::steady_clock::time_point t0,
                       ScanRecord* rec);
  // State, pose and record of a processed sweep (`t0`: its start, `t4`: end of registration).
  void PublishScan(double t_end,
                   bool registered,
                   std::chrono::steady_clock::time_point t0,
                   std::chrono::steady_clock::time_point t4,
                   ScanRecord* rec);
  // The latest accepted fix of the sweep (t_prev - 50 ms, t_end]: the one the prior and the
  // observer take (nullptr: none).
  const AcceptedFix* LatestFix(double t_prev, double t_end) const;
  // A fix inside the sweep (t_prev, t_end], the ones the tracks and the filter take.
  static bool InSweep(const AcceptedFix& f, double t_prev, double t_end) {
    return f.t_s > t_prev - 1e-9 && f.t_s <= t_end + 1e-9;
  }
  // Mode gnss: the observer input from the sweep's last fix (nullopt: none).
  std::optional<Eigen::Vector3d> GnssOnlyPosition(double t_prev, double t_end) const;
  // Adds this sweep's fixes to the T_W_G alignment (tracks of the odometry or, in mode gnss,
  // the dead-reckoned heading track).
  void AddAlignmentPairs(const Eigen::Isometry3d& correction, double t_prev, double t_end);
  // The antenna position `p_ant` replaced by the heading-dead-reckoned track (false: the fix did
  // not move far enough for a step, skip it).
  bool DeadReckonAntenna(const AcceptedFix& f,
                         const Eigen::Isometry3d& T_wb,
                         Eigen::Vector3d* p_ant);
  // Eqs. (4)-(5): the origin of T_W_G and the health check of an accepted-status fix against
  // the prediction (kNone: healthy).
  GnssReject CheckFixAgainstPrediction(const AcceptedFix& a, double t_s);
  // Counts a rejected fix of the sweep and returns the decision.
  GnssFixDecision RejectFix(GnssReject reason);
  void FinishCalibration(double t_s);
  void PropagateLive(const ImuSample& s);
  // `t_end_s`: ScanEnd(c), computed once by AddScan.
  void ProcessScan(const PointCloud& c, double t_end_s);
  // `hold_velocity`: the accelerometer ignored (zero acceleration in W), the gyro kept.
  void BuildImuTrajectory(const NavState& start,
                          double t_end_s,
                          ImuTrajectory* traj,
                          bool hold_velocity = false) const;
  // The IMU-integrated sweep from `start` to `end` changes the horizontal velocity faster than a
  // ground vehicle can (ImuConfig::max_horizontal_accel_mps2).
  bool ImplausibleVelocityChange(const NavState& start, const NavState& end) const;
  void BuildConstantVelocityTrajectory(double t_end_s, ImuTrajectory* traj) const;
  // GNSS body position in W at time t from a fix (lever arm removed with the attitude at t).
  Eigen::Vector3d GnssBodyInWorld(const AcceptedFix& f,
                                  const Eigen::Quaterniond& q_world_body) const;
  double GnssWeight(double sigma_m) const;
  void RepropagateLive();
  // Counts a fix failing the health check; true once mode gnss has lost the fixes.
  bool LosesGnssTrack();

  Config config_;
  Extrinsics extrinsics_;
  Eigen::Vector3d gravity_world_mps2_;

  // Estimator state: the observer's, and the health of the start and of the last sweep.
  ObserverState observer_;
  bool initialized_ = false;      // IMU calibration done (lo: the first sweep processed)
  bool gnss_healthy_ = false;     // the last fix passed the checks
  bool registration_ok_ = false;  // the last sweep registered with enough correspondences
  bool degraded_ = false;         // the last sweep: no registration, or a fault
  ImuCalibration calibration_;
  std::vector<ImuSample> calibration_samples_;
  std::deque<ImuSample> imu_buffer_;  // raw samples from the last one <= state time onwards
  double last_imu_t_s_ = -1e300;
  double last_scan_end_s_ = -1e300;
  double last_scan_start_s_ = -1e300;  // of the last processed sweep (lidar gaps)
  double last_scan_span_s_ = 0.0;
  double last_gnss_t_s_ = -1e300;
  NavState live_;  // high-rate propagation
  BodyImu live_prev_;
  bool live_has_prev_ = false;
  std::optional<PointCloud> pending_scan_;
  double pending_end_s_ = 0.0;

  // Mode lo: the last two scan poses for the constant-velocity model.
  std::vector<StampedPose> lo_history_;

  // GNSS.
  std::optional<GaussKruger> projection_;
  std::optional<Geodetic> gnss_origin_;  // the projection's origin (Odometry::GnssOrigin)
  EnuAlignment alignment_;
  std::deque<AcceptedFix> fixes_;  // accepted since the previous scan (and the one before)
  Eigen::Vector3d first_fix_world_antenna_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d first_fix_enu_ = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> prev_gnss_body_world_;  // at the previous scan end (precise fix)
  std::optional<Eigen::Vector3d> prev_meas_position_;
  GnssFilter filter_;
  CourseWindow course_window_;  // straight windows of the odometry track (GnssFilter::UpdateCourse)
  Eigen::Isometry3d filter_T_world_enu0_ = Eigen::Isometry3d::Identity();  // T_W_G at its start
  // Registration covariance of the last sweep about the sensor (t, theta); translation floored.
  Eigen::Matrix<double, 6, 6> reg_cov_ = Eigen::Matrix<double, 6, 6>::Identity();
  // Mode gnss: the heading-dead-reckoned antenna track for the T_W_G yaw (no odometry track).
  bool dr_started_ = false;
  int health_streak_ = 0;   // consecutive fixes failing Eq. (5)
  bool gnss_lost_ = false;  // mode gnss: the prediction left the fixes; restart from them
  Eigen::Vector3d dr_prev_enu_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d dr_world_ = Eigen::Vector3d::Zero();
  int scan_gnss_accepted_ = 0;
  int scan_gnss_rejected_ = 0;
  GnssReject scan_gnss_reject_ = GnssReject::kNone;
  bool scan_gnss_jump_ = false;
  bool scan_imu_gap_ = false;
  bool scan_out_of_order_ = false;
  // The gyro-only heading (fusion/gyro_heading.h) from the calibration's end; a gap in its
  // integration (an IMU gap) restarts the filter's reference. Its offset turns the integrated
  // heading into the reference (0 until a restart); the yaw drift the keyframes' registrations
  // claimed before the filter started seeds psi_c's variance.
  GyroHeading gyro_;
  double gyro_start_s_ = 0.0;
  double gyro_t_s_ = 0.0;  // the filter's gyro states are at this time
  double gyro_yaw_ = 0.0;  // the integrated heading then
  double gyro_offset_ = 0.0;
  bool gyro_break_ = false;
  // The roll, pitch and yaw drift variance the keyframes' registrations claimed before the
  // filter started (seeds the levelling's and psi_c's variance).
  Eigen::Vector3d pre_filter_drift_var_ = Eigen::Vector3d::Zero();
  // The accelerometer's levelling windows (fusion/gravity_level.h) from the filter's start, and
  // their constants (set there).
  LevelWindow level_window_;
  LevelWindowConfig level_config_;

  // Registration and maps.
  VoxelMap map_;
  GroundClassifier ground_;
  AdaptiveThreshold threshold_;
  KeyframeMap keyframes_;
  Eigen::Vector3d last_prune_position_ = Eigen::Vector3d::Zero();
  bool map_has_data_ = false;

  // Reused per-scan buffers (no allocation per point in steady state), apart from the state.
  struct ScanScratch {
    std::vector<std::uint32_t> idx_map;
    std::vector<std::uint32_t> idx_reg;
    std::vector<Eigen::Vector3f> source_world;
    std::vector<Eigen::Vector3f> source_normals;  // ground normals (zero: point-to-point)
    std::vector<Eigen::Matrix<float, 3, 4>> bin_poses;
    VoxelSet voxel_set;
    VoxelSet voxel_set_reg;
    CorrespondenceCache correspondences;  // ICP's correspondence lists, for its covariance
  };
  ScanScratch scratch_;
  // The last sweep: its trajectory and its map-resolution points, deskewed (then registered) in W.
  std::vector<Eigen::Vector3f> deskewed_world_;
  ImuTrajectory trajectory_;

  // Outputs.
  std::vector<StampedPose> scan_poses_;
  ScanRecord last_record_;
  std::vector<ScanRecord> records_;
  FaultCounters faults_;
  GnssCounters gnss_counts_;
  // The filter's held-fix counts already taken into gnss_counts_ (GnssDecision::kHeld).
  int held_confirmed_seen_ = 0;
  int held_dropped_seen_ = 0;
};

}  // namespace fusion
