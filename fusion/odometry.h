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
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "fusion/config.h"
#include "fusion/extrinsics.h"
#include "fusion/gnss_filter.h"
#include "fusion/gnss_reject.h"
#include "fusion/keyframes.h"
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
  // The ENU frame in W after the scan (State::T_world_enu), and whether its yaw was known then
  // (State::gnss_yaw_known): the pose published at this scan is at T_world_enu^-1 T_world_body
  // in ENU.
  Eigen::Isometry3d T_world_enu = Eigen::Isometry3d::Identity();
  bool gnss_yaw_known = false;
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
  int latency_updates = 0;        // gnss_filter.h: latency windows fused (speed changes, turns)
  int course_updates = 0;         // gnss_filter.h: straight windows fused (track yaw vs heading)
  int course_rejected = 0;        // gnss_filter.h: straight windows its chi^2 gate dropped
  int heading_updates = 0;        // gnss_filter.h: gyro heading updates of psi_c
  int heading_drifts = 0;         // gnss_filter.h: of them, past the gate (psi_c's drift grown)
  int heading_rejected = 0;       // gnss_filter.h: gyro headings held out by the gate
  int gyro_restarts = 0;          // gnss_filter.h: gyro heading restarts after an IMU gap
  double gyro_bias_dps = 0.0;     // gnss_filter.h: the gyro's residual z bias (last), deg/s
  int level_updates = 0;          // gnss_filter.h: accelerometer levelling updates
  int level_drifts = 0;           // gnss_filter.h: of them, past the gate (levelling grown)
  int level_rejected = 0;         // gnss_filter.h: levelling windows held out by the gate
  double accel_bias_mg = 0.0;     // gnss_filter.h: the accelerometer's horizontal bias (last)
  double level_scale_max = 1.0;   // gnss_filter.h: largest adaptive scale of the levelling drift
  double track_yaw_deg = 0.0;     // gnss_filter.h: the estimated track yaw psi_e (last)
  double track_roll_deg = 0.0;    // gnss_filter.h: the estimated track roll and pitch (last)
  double track_pitch_deg = 0.0;
  // gnss_filter.h: 1-sigma of T_W_G's yaw psi_g (last); NaN (null in report.json) until the
  // filter starts, and in modes without it.
  double frame_yaw_sigma_deg = std::numeric_limits<double>::quiet_NaN();
  int restarts = 0;  // mode gnss: restarts from the fixes after losing them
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

// The GNSS filter's settings (fusion/gnss_filter.h) that follow from the configuration: its
// gnss_* keys and the IMU's error model behind the gyro heading and the levelling, the
// references on as the keys set them. The odometry runs the filter in glio with gnss_fusion:
// filter only, and sets the alignment's priors from the first fixes it aligned (the defaults
// here).
GnssFilterConfig GnssFilterConfigOf(const Config& config);

class Odometry {
 public:
  // Throws std::invalid_argument naming the key if Validate(config) finds an error.
  Odometry(const Config& config, const Extrinsics& extrinsics);
  ~Odometry();
  Odometry(Odometry&&) noexcept;
  Odometry& operator=(Odometry&&) noexcept;
  // A copy continues from the same state (a benchmark times scans from one warmed-up core).
  Odometry(const Odometry& other);
  Odometry& operator=(const Odometry& other);

  void AddImu(const ImuSample& s);
  // Sec. 2.1 (3) and Eqs. (3)-(5): the fix's checks; the decision (also counted in
  // GnssCounts() and the next ScanRecord).
  GnssFixDecision AddGnss(const GnssFix& f);
  void AddScan(const PointCloud& c);
  // Processes a scan still waiting for IMU data (IMU extrapolated to its end).
  void Flush();

  // The estimate at the last processed scan's end, built from the estimator's state.
  State state() const;
  // IMU-propagated body pose at the latest IMU time (high rate; lo: the last scan pose).
  StampedPose LatestPose() const;
  const std::vector<StampedPose>& ScanPoses() const;
  const ScanRecord& LastRecord() const;
  const std::vector<ScanRecord>& Records() const;
  // The last processed scan, deskewed and registered, in W (map resolution).
  std::vector<Eigen::Vector3d> DeskewedScan() const;
  const KeyframeMap& Keyframes() const;
  const VoxelMap& LocalMap() const;
  const FaultCounters& Faults() const;
  const GnssCounters& GnssCounts() const;
  // The GNSS filter of gnss_fusion: filter (fusion/gnss_filter.h): state, adaptive factors.
  const GnssFilter& GnssFilterState() const;
  // The geodetic origin of the GNSS plane frame G (Eq. 3: the first usable fix), once a fix has
  // set it. With State::T_world_enu it places a pose on the Earth: p_G = T_world_enu^-1 p_W is
  // GaussKruger(origin) plane coordinates (fusion/gnss.h).
  std::optional<Geodetic> GnssOrigin() const;
  const Config& config() const;

 private:
  // The estimator's state, its stages and scratch buffers (fusion/odometry_impl.h).
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fusion
