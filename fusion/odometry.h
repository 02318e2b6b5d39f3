// GLIO: GNSS/LiDAR/IMU odometry with a hierarchical nonlinear observer (Sun et al., Remote
// Sensing 2024, 16, 2907), with the lio (no GNSS, DLIO-like) and lo (LiDAR only, constant
// velocity, KISS-ICP-like) modes in the same code path.
//
// Use: construct with a validated Config and the Extrinsics, then feed messages in time order:
//   fusion::Odometry odo(config, extrinsics);
//   odo.AddImu(imu); odo.AddGnss(fix); odo.AddScan(cloud); ...
//   odo.ScanPoses();    // one T_world_body per processed scan (at the scan's end)
//   odo.LatestPose();   // IMU-rate pose
//
// Frames: the world W has its origin at the body pose at the end of the static IMU calibration
// (the first `fusion.imu_calibration_s` of IMU data; the robot must stand still), z against gravity
// (roll/pitch from the accelerometer) and yaw 0 along the body's initial heading. In mode lo W is
// the body pose at the first scan. T_world_enu maps the Gauss-Krueger ENU plane (origin at the
// first usable fix) into W; its yaw is estimated from the tracks (see fusion/gnss.h).
//
// Scans: a scan is processed once IMU data up to its last point's time has arrived (it waits in
// a one-scan buffer; a following scan or Flush() processes it with the IMU extrapolated). In mode
// lo it is processed at once. Scans before the end of the calibration are skipped (counted in
// Faults::scans_before_init).
#pragma once

#include <Eigen/Geometry>
#include <chrono>
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "fusion/config.h"
#include "fusion/extrinsics.h"
#include "fusion/gnss.h"
#include "fusion/gnss_filter.h"
#include "fusion/ground.h"
#include "fusion/imu.h"
#include "fusion/keyframes.h"
#include "fusion/observer.h"
#include "fusion/registration.h"
#include "fusion/types.h"
#include "fusion/voxel_map.h"

namespace fusion {

// Latest estimate (at the last processed scan's end).
struct State {
  double t_s = 0.0;
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
  Eigen::Vector3d v_world_body_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();      // body frame
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero();      // body frame
  Eigen::Isometry3d T_world_enu = Eigen::Isometry3d::Identity();  // T_W_G
  // Health flags.
  bool initialized = false;      // IMU calibration done (lo: first scan seen)
  bool gnss_origin_set = false;  // T_W_G translation known
  bool gnss_yaw_known = false;   // T_W_G yaw estimated from the tracks
  bool gnss_healthy = false;     // the last fix passed the checks
  bool registration_ok = false;  // the last scan registered with enough correspondences
  bool degraded = false;         // last scan: no registration, or a fault
};

// Per-scan stage timings, milliseconds (steady clock; output only, never used by the estimate).
struct StageTimes {
  double preprocess_ms = 0.0;  // finite/range/box filter + map-resolution subsampling
  double deskew_ms = 0.0;      // IMU trajectory (Eqs. 6-7) + per-bin poses + point transforms
  double subsample_ms = 0.0;   // registration-resolution subsampling + ground classification
  double icp_ms = 0.0;         // nearest neighbours + ICP (Eqs. 9-12)
  double map_ms = 0.0;         // observer, map update, pruning, keyframes
  double total_ms = 0.0;
};

// Fault bits of a ScanRecord.
enum FaultBits : std::uint32_t {
  kFaultEmptyScan = 1u << 0,
  kFaultNanPoints = 1u << 1,
  kFaultImuGap = 1u << 2,
  kFaultGnssJump = 1u << 3,
  kFaultOutOfOrder = 1u << 4,
  kFaultRegistration = 1u << 5,
  kFaultMalformedScan = 1u << 6,
  kFaultImuInconsistent = 1u << 7,  // implausible accelerometer: the sweep held the velocity
  kFaultLidarGap = 1u << 8,         // sweeps were lost before this one
};

struct ScanRecord {
  double t_start_s = 0.0;
  double t_end_s = 0.0;
  StageTimes times;
  std::size_t points_in = 0;
  std::size_t points_after_filter = 0;  // finite, in range, outside the self box
  std::size_t points_map = 0;           // after map-resolution subsampling (deskewed, mapped)
  std::size_t points_registration = 0;  // after registration-resolution subsampling
  int correspondences = 0;
  int ground_correspondences = 0;  // of those, point-to-plane on ground voxels (registration.h)
  int icp_iterations = 0;
  double tau_m = 0.0;
  double delta_p_m = 0.0;  // Eq. (11) term of tau
  int gnss_accepted = 0;   // fixes since the previous scan
  int gnss_rejected = 0;
  GnssReject gnss_last_reject = GnssReject::kNone;
  bool gnss_used = false;     // a fix entered prior (kappa) and observer input
  double gnss_weight = 0.0;   // its weight in the observer input
  bool rho_fallback = false;  // sec. 2.5: GNSS translation replaced the registration's
  // gnss_fusion: filter (fusion/gnss_filter.h): fixes of this sweep the filter used / rejected,
  // the last one's normalised innovation squared.
  int gnss_filter_accepted = 0;
  int gnss_filter_rejected = 0;
  double gnss_nis = 0.0;
  // Registration covariance (fusion/registration.h) about the sensor: the largest and smallest
  // translation 1-sigma and the yaw 1-sigma; 0 without a registration.
  double reg_sigma_max_m = 0.0;
  double reg_sigma_min_m = 0.0;
  double reg_sigma_yaw_deg = 0.0;
  bool keyframe_added = false;
  std::uint32_t faults = 0;  // FaultBits
  // Memory after the scan: the local map S (bounded: far voxels are removed) and the keyframe
  // map M (grows with the distance driven; it is the output map).
  std::size_t local_map_bytes = 0;
  std::size_t keyframe_map_bytes = 0;
  std::size_t keyframes = 0;
};

struct FaultCounters {
  int empty_scans = 0;
  int scans_with_nan = 0;
  long nan_points = 0;
  int malformed_scans = 0;
  int imu_gaps = 0;
  int gnss_jumps = 0;  // fixes rejected by the health check
  int out_of_order_imu = 0;
  int out_of_order_scans = 0;
  int out_of_order_gnss = 0;
  int registration_failures = 0;
  int scans_before_init = 0;
  // Sweeps whose accelerometer changed the horizontal velocity faster than a ground vehicle can
  // (ImuConfig::max_horizontal_accel_mps2: a spike, shock or glitch); predicted with the
  // velocity held.
  int imu_inconsistent = 0;
  // Sweeps that started more than half a sweep after the previous one ended (lost scans).
  int lidar_gaps = 0;
};

struct GnssCounters {
  int received = 0;
  int accepted = 0;
  int rejected_no_fix = 0;
  int rejected_few_satellites = 0;
  int rejected_health = 0;
  int rejected_not_aligned = 0;  // before initialisation / before T_W_G's origin
  int used = 0;                  // entered the estimate (prior and observer, or the filter)
  int rho_fallbacks = 0;
  int rejected_innovation = 0;    // gnss_filter.h: innovation chi^2
  int rejected_displacement = 0;  // gnss_filter.h: displacement chi^2
  int realignments = 0;           // gnss_filter.h: re-alignments after a long rejection
  double drift_scale_max = 1.0;   // gnss_filter.h: largest adaptive scale of the drift noise
  double latency_s = 0.0;         // gnss_filter.h: the estimated fix latency (last)
  int restarts = 0;               // mode gnss: restarts from the fixes after losing them
};

// What AddGnss did with a fix.
enum class GnssOutcome {
  kAccepted,    // passed the checks: it enters the prior, observer, tracks or filter
  kRejected,    // failed a check (GnssFixDecision::reason)
  kOutOfOrder,  // not after the previous fix (FaultCounters::out_of_order_gnss)
  kIgnored,     // the mode reads no GNSS (lio, lo)
};

struct GnssFixDecision {
  GnssOutcome outcome = GnssOutcome::kIgnored;
  GnssReject reason = GnssReject::kNone;  // of kRejected
  bool accepted() const { return outcome == GnssOutcome::kAccepted; }
};

class Odometry {
 public:
  // Throws std::invalid_argument naming the key if Validate(config) finds an error.
  Odometry(const Config& config, const Extrinsics& extrinsics);

  void AddImu(const ImuSample& s);
  // Sec. 2.1 (3) and Eqs. (3)-(5): the fix's checks; the decision (also counted in
  // GnssCounts() and the next ScanRecord).
  GnssFixDecision AddGnss(const GnssFix& f);
  void AddScan(const PointCloud& c);
  // Processes a scan still waiting for IMU data (IMU extrapolated to its end).
  void Flush();

  const State& state() const { return state_; }
  // IMU-propagated body pose at the latest IMU time (high rate; lo: the last scan pose).
  StampedPose LatestPose() const;
  const std::vector<StampedPose>& ScanPoses() const { return scan_poses_; }
  const ScanRecord& LastRecord() const { return last_record_; }
  const std::vector<ScanRecord>& Records() const { return records_; }
  // The last processed scan, deskewed and registered, in W (map resolution).
  std::vector<Eigen::Vector3d> DeskewedScan() const;
  const KeyframeMap& Keyframes() const { return keyframes_; }
  const VoxelMap& LocalMap() const { return map_; }
  const FaultCounters& Faults() const { return faults_; }
  const GnssCounters& GnssCounts() const { return gnss_counts_; }
  // The GNSS filter of gnss_fusion: filter (fusion/gnss_filter.h): state, adaptive factors.
  const GnssFilter& GnssFilterState() const { return filter_; }
  const Config& config() const { return config_; }

 private:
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
  // glio with gnss_fusion: filter: GNSS corrects the output frame only (fusion/gnss_filter.h).
  bool FiltersGnss() const {
    return config_.mode == Mode::kGlio && config_.gnss.fusion == GnssFusion::kFilter;
  }
  // The odometry frame O -> W: the filter's drift correction (identity otherwise).
  Eigen::Isometry3d OutputCorrection() const;
  // ENU -> W as currently estimated.
  Eigen::Isometry3d WorldFromEnu() const;

  // Stages of ProcessScan (odometry_stages.cc, odometry_gnss.cc), in the order of Algorithm 1.
  // The record of a sweep: its times, sizes and the faults and fixes since the previous one.
  ScanRecord BeginRecord(const PointCloud& cloud, double t_end);
  // Out-of-order sweeps (recorded, false) and lost sweeps (kFaultLidarGap).
  bool CheckSweepOrder(const PointCloud& cloud, double t_end, double t_prev, ScanRecord* rec);
  // Sec. 2.1 (1): filtered points (idx_filtered_) and the map-resolution subsample (idx_map_).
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
  void StartGnssFilter(double t_end);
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

  // Estimator state.
  State state_;
  ObserverState observer_;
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
  EnuAlignment alignment_;
  std::deque<AcceptedFix> fixes_;  // accepted since the previous scan (and the one before)
  Eigen::Vector3d first_fix_world_antenna_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d first_fix_enu_ = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> prev_gnss_body_world_;  // at the previous scan end (precise fix)
  std::optional<Eigen::Vector3d> prev_meas_position_;
  GnssFilter filter_;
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

  // Registration and maps.
  VoxelMap map_;
  GroundClassifier ground_;
  AdaptiveThreshold threshold_;
  KeyframeMap keyframes_;
  Eigen::Vector3d last_prune_position_ = Eigen::Vector3d::Zero();
  bool map_has_data_ = false;

  // Reused per-scan buffers (no allocation per point in steady state).
  std::vector<std::uint32_t> idx_filtered_;
  std::vector<std::uint32_t> idx_map_;
  std::vector<std::uint32_t> idx_reg_;
  std::vector<Eigen::Vector3f> deskewed_world_;
  std::vector<Eigen::Vector3f> source_world_;
  std::vector<Eigen::Vector3f> source_normals_;  // ground normals (zero: point-to-point)
  std::vector<Eigen::Matrix<float, 3, 4>> bin_poses_;
  VoxelSet voxel_set_;
  VoxelSet voxel_set_reg_;
  ImuTrajectory trajectory_;

  // Outputs.
  std::vector<StampedPose> scan_poses_;
  ScanRecord last_record_;
  std::vector<ScanRecord> records_;
  FaultCounters faults_;
  GnssCounters gnss_counts_;
};

}  // namespace fusion
