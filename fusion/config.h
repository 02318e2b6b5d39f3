// Configuration of the GLIO fusion core (scenario keys fusion.*). Defaults are the paper's
// (Sun et al., Remote Sensing 2024) or, where it is silent, those of its bases KISS-ICP
// (Vizzo et al., RA-L 2023) and DLIO (Chen et al., ICRA 2023); each default names its source.
#pragma once

#include <string>
#include <vector>

#include "fusion/ground.h"
#include "fusion/observer.h"
#include "fusion/registration.h"

namespace fusion {

enum class Mode {
  kGlio,  // full pipeline of the paper
  kLio,   // without GNSS (DLIO-like)
  kLo,    // LiDAR only, constant-velocity deskew (KISS-ICP-like)
  // Beyond the paper: GNSS only, the IMU-propagated fixes with the same GNSS checks (status,
  // satellites, Eq. 5), no LiDAR; the baseline every report compares glio against.
  kGnss,
};

// How glio fuses GNSS (fusion/gnss_filter.h).
enum class GnssFusion {
  kFilter,  // beyond the paper: drift / alignment / bias / latency filter on the output frame
  kPaper,   // the paper's: each fix into the Eq. (7) prior and the observer, weighted per fix
};

inline const char* ToString(Mode m) {
  switch (m) {
    case Mode::kGlio:
      return "glio";
    case Mode::kLio:
      return "lio";
    case Mode::kLo:
      return "lo";
    case Mode::kGnss:
      return "gnss";
  }
  return "glio";
}

// Modes that read GNSS fixes / LiDAR sweeps.
inline bool UsesGnss(Mode m) { return m == Mode::kGlio || m == Mode::kGnss; }
inline bool UsesLidar(Mode m) { return m != Mode::kGnss; }

// GNSS (sec. 2.1 (3), 2.2, 2.5) and its fusion; keys fusion.gnss_* and fusion.registration_*.
struct GnssConfig {
  double health_distance_m = 5.0;     // d_G, sec. 2.2
  double registration_check_m = 0.5;  // rho, sec. 2.5
  int min_satellites = 4;             // sec. 2.1 (3): fewer satellites are discarded
  // Beyond the paper: the fix is trusted in proportion to its covariance, floored per status
  // (1-sigma, metres). A fix is fused with weight sigma_reg^2 / (sigma_reg^2 + sigma_fix^2).
  double sigma_fixed_m = 0.02;
  double sigma_float_m = 0.3;
  double sigma_single_m = 1.5;
  double registration_sigma_m = 0.05;  // 1-sigma of a scan-to-map registration
  double sync_s = 0.06;                // a fix this close to a scan end is "synchronised" (kappa)
  double velocity_kappa = 0.0;         // kappa of the Eq. (7) velocity term (paper: 1)
  double yaw_baseline_m = 5.0;         // T_W_G yaw: travel before the first track alignment
  double yaw_freeze_m = 40.0;          // T_W_G yaw: refined until this track length
  // Error-aware fusion (fusion/gnss_filter.h). The correlation times of the receiver's bias per
  // status are assumptions from how each solution is formed (Groves 2013, sec. 9.3-9.4, 10.4):
  // a fixed solution's residual error is carrier multipath, correlated over seconds; a float
  // solution's is dominated by the float ambiguities, which converge over tens of seconds; a
  // single solution's by code multipath and atmosphere, correlated over a minute and more.
  GnssFusion fusion = GnssFusion::kFilter;
  double bias_tau_fixed_s = 5.0;
  double bias_tau_float_s = 20.0;
  double bias_tau_single_s = 60.0;
  double bias_fraction = 0.9;    // share of a fix's variance that is the slow bias
  double latency_sigma_s = 0.1;  // prior 1-sigma of the fix latency (PX4 assumes 0.11 s)
  double gate_chi2 = 16.27;      // innovation and displacement gates: chi^2(3) at 99.9 %
  int adaptive_window = 50;      // fixes in the innovation-based noise adaptation
  // Fixes rejected without a break for this long re-align the filter (gnss_filter.h). Longer
  // than a wrong integer fix survives before the satellites' motion exposes it (tens of seconds,
  // an assumption: REALISM-FACTS part 2 sec. 4 found no published duration).
  double realign_s = 60.0;
  // Largest adaptive scales of the drift noise (gnss_filter.h, AdaptDrift), horizontal (on t_c's
  // x and y) and vertical (on t_c's height); 1 turns a scale off. A scale grows (x1.05 per fix)
  // only while accepted RTK-fixed fixes show a mean innovation the model calls impossible; 1000
  // (in variance: 32x the registration's sigma, about 3 cm per keyframe against the 1 mm floor)
  // lets the horizontal drift follow an along-row slip the registration does not report
  // (gnss_filter_test: 0.57 -> 0.26 m). Measured with the running mean judged by its own
  // covariance (`glio run SCENARIO --seed N --set run.modes=glio`, anchored ATE).
  // The vertical scale is off: a fixed solution's height carries multipath errors of 5 cm that
  // hold 10-20 s, longer than its bias's 5 s, which the mean takes for the odometry's drift.
  // Both at 1000 against the horizontal alone: standard seed 6 0.0456 m (1.31x of lio's 0.0347 m)
  // against 0.0342 m, peach seed 6 0.0329 m (1.11x of lio's 0.0297 m) against 0.0289 m; field,
  // seeds 1, 3, 5, 6, 8: 0.103, 0.119, 0.124, 0.152, 0.062 m against 0.098, 0.120, 0.105, 0.114,
  // 0.084 m with both at 1. What the vertical scale is for, a 16-beam odometry's tilted frame (its
  // track climbs 7 mm per metre: vineyard seed 2, 0.132 m with it against 0.150 m, 1.17x of GNSS
  // alone), the levelling state takes in part (gnss_filter.h).
  double drift_scale_max = 1000.0;
  double drift_scale_vertical_max = 1.0;
  // Prior 1-sigma, per axis, of the odometry track's rotation D against the body's attitude
  // (gnss_filter.h): a LiDAR-body calibration error turns and tilts the registered track, not the
  // heading. The straight windows of the track (the non-holonomic constraint) estimate it. 0, the
  // default, holds D at the identity, as the paper's system does (it has no such state): right
  // for a calibrated rig, where a few noisy windows against a wide prior only add their noise
  // (quick, seed 1: 0.030 -> 0.054 m with 1 deg, from one window's 0.19 deg climb). For a
  // targetless LiDAR-IMU calibration, whose residuals are below 0.04 rad (2.3 deg, Jiao et al.
  // 2019), 1 deg (about 2 sigma): field, whose 0.5 deg mount yaw turns the track by 0.48 deg,
  // 0.631 -> 0.062 m at seed 1. (The key keeps its name: the yaw was its first axis.)
  double odometry_yaw_sigma_deg = 0.0;
  // Floor of the registration covariance (1-sigma per axis, metres) added at each keyframe as
  // the odometry's drift. The J^T J estimate of a well-constrained 128-beam orchard scan is
  // 0.5-2 mm; the floor keeps a noiseless scene from claiming zero drift. (registration_sigma_m
  // stays the per-fix weight of gnss_fusion: paper; as a floor it would claim 5 cm of drift per
  // keyframe, ten times what the estimate and the lio runs show.)
  double registration_drift_floor_m = 0.001;
  // The gyro's heading as a reference for the odometry's heading drift psi_c (gnss_filter.h,
  // UpdateHeading; its error model is imu.gyro_*), and the accelerometer as an inclinometer of
  // the odometry frame, a reference for the levelling (gnss_filter.h, UpdateLevel;
  // fusion/gravity_level.h; its error model is imu.accel_*), over windows of level_window_s. Both
  // rest on a still robot during the static calibration (the simulator's robot stands braked).
  // On by default. Measured with both on against both off, anchored ATE by the first position
  // and heading (metrics_anchor.h), `glio sweep S --seeds 10` and `glio run S --seed N --set
  // run.modes=[glio]`, misses (> 1.05x min(lio, gnss)) and rotation above lio's: vineyard misses
  // 7 -> 3 of 10 (seed 2 2.18x -> 0.86x, seed 8 1.82x -> 0.61x; seeds 5, 7, 9 at 1.16-1.19x, the
  // heading a 3 s calibration of the gyro bias cannot hold and the 16-beam height), rotation
  // 0.15-0.56 deg -> 0.17-0.26 deg; faults misses 0 -> 0, rotation above lio's 4 -> 1 (seed 9
  // 0.059 -> 0.033 m); standard misses 0 -> 1 (seed 5 1.07x, 0.022 m against lio's 0.021 m),
  // rotation above lio's 4 -> 2, glio 0.021-0.095 m -> 0.022-0.060 m (seed 7 0.076 -> 0.030 m).
  bool gyro_heading = true;
  bool gravity_level = true;
  double level_window_s = 5.0;
  // Largest adaptive scale of the levelling's drift noise, taught by the windows alone
  // (gnss_filter.h, UpdateLevel): 1000 in variance, about 30x the registrations' roll and pitch.
  double level_scale_max = 1000.0;
};

// IMU (sec. 2.1 (2)); keys fusion.imu_* and fusion.gravity_mps2.
struct ImuConfig {
  double calibration_s = 3.0;  // static bias calibration, sec. 2.1 (2)
  double max_gap_s = 0.1;      // longer gaps between IMU samples are faults
  // Beyond the paper: the largest horizontal acceleration, averaged over a sweep, that a ground
  // vehicle can have (tyre-ground friction mu g, mu < 1; odometry_imu.cc, IMU plausibility).
  double max_horizontal_accel_mps2 = 9.81;
  double gravity_mps2 = 9.80665;  // DLIO
  // The gyro's error model for the heading reference (fusion.gnss_gyro_heading), z axis.
  // Defaults: Xsens MTi-630 data sheet, noise density 0.007 deg/s/sqrt(Hz) and in-run bias
  // stability 8 deg/h; its scale-factor error is not in the excerpts found (REALISM-FACTS part 2
  // sec. 6), so 1000 ppm, the MTi-1 class gyro non-linearity (0.1 %FS), as an assumption.
  double gyro_noise_density_dps_rthz = 0.007;
  double gyro_bias_instability_dph = 8.0;
  double gyro_scale_error_ppm = 1000.0;
  // The accelerometer's error model for the levelling reference (fusion.gnss_gravity_level),
  // horizontal axes. Noise density: MTi-630 data sheet, 60 ug/sqrt(Hz). The horizontal bias
  // after the static calibration (which takes it for tilt): the turn-on residual of an
  // industrial MEMS accelerometer, 1 mg (an assumption; the simulator's MTi-630 preset uses it),
  // and the triad's axis misalignment, 0.1 deg after factory calibration (ADIS16475 data sheet),
  // which turns g into a body-fixed 1.7 mg: 2 mg in quadrature.
  double accel_noise_density_ug_rthz = 60.0;
  double accel_bias_sigma_mg = 2.0;
};

// Preprocessing (sec. 2.1 (1)), subsampling (KISS-ICP: map at 0.5 v, registration 1.5 v), the
// local map and the keyframes (Algorithm 1).
struct MapConfig {
  double self_box_m = 1.0;        // 1 m^3 box filter around the LiDAR, sec. 2.1 (1)
  double min_range_m = 0.5;       // KISS-ICP min_range
  double max_range_m = 60.0;      // r_max of Eq. (11); also the local-map radius (KISS-ICP)
  double voxel_size_m = 0.5;      // map voxel v (KISS-ICP uses max_range/100; orchards need finer)
  int max_points_per_voxel = 20;  // KISS-ICP max_points_per_voxel
  double deskew_bin_s = 0.0002;   // points share the deskew pose of their 0.2 ms time bin
  double keyframe_distance_m = 5.0;     // Algorithm 1 keyframes, = d_G
  double keyframe_rotation_deg = 30.0;  // DLIO keyframe/threshD-like rotation threshold
  // Algorithm 1: the registration target S (sec. 2.4's voxel-grid local map) is built from the
  // keyframes near the robot. With true every registered scan enters it instead (KISS-ICP's
  // local map; mode lo always does this). Keyframes are the default: on the simulated standard
  // orchard (128 beams) both give the same accuracy and the keyframe map is 30 % faster per scan.
  bool every_scan = false;
};

// The scenario keys stay flat (fusion.voxel_size_m, ...; VisitFields below); the C++ fields are
// grouped by the stage that reads them, each default given once.
struct Config {
  Mode mode = Mode::kGlio;
  GnssConfig gnss;
  ImuConfig imu;
  MapConfig map;
  // Registration (sec. 2.4, Eqs. 9-12; fusion/registration.h): ICP, tau, ground residuals and
  // TBB threads (same result for any thread count).
  IcpConfig icp;
  GroundConfig ground;  // the ground classifier (fusion/ground.h), keys fusion.ground.*
  // Observer (sec. 2.5, Eq. 13; fusion/observer.h), DLIO defaults geo/Kq, Kgb, Kp, Kv, Kab.
  ObserverGains observer;
};

// Single-key ranges (those VisitFields declares) and cross-field rules; each entry is one
// message naming the key, e.g. "fusion.voxel_size_m: must be in [0.05, 5], got 0". Empty: valid.
std::vector<std::string> Validate(const Config& config);

// Scenario keys (protocol: worlds/world_config.h).
template <class V>
void VisitFields(Config& c, V& v) {
  v.Choice("mode", &c.mode,
           {{"glio", Mode::kGlio}, {"lio", Mode::kLio}, {"lo", Mode::kLo}, {"gnss", Mode::kGnss}});
  v.Value("gnss_health_distance_m", &c.gnss.health_distance_m, 0.1, 100.0);
  v.Value("registration_check_m", &c.gnss.registration_check_m, 0.01, 10.0);
  v.Value("gnss_min_satellites", &c.gnss.min_satellites, 0, 64);
  v.Value("gnss_sigma_fixed_m", &c.gnss.sigma_fixed_m, 0.001, 10.0);
  v.Value("gnss_sigma_float_m", &c.gnss.sigma_float_m, 0.001, 50.0);
  v.Value("gnss_sigma_single_m", &c.gnss.sigma_single_m, 0.001, 100.0);
  v.Value("registration_sigma_m", &c.gnss.registration_sigma_m, 0.001, 10.0);
  v.Value("gnss_sync_s", &c.gnss.sync_s, 0.0, 1.0);
  v.Value("gnss_velocity_kappa", &c.gnss.velocity_kappa, 0.0, 1.0);
  v.Value("gnss_yaw_baseline_m", &c.gnss.yaw_baseline_m, 0.5, 1000.0);
  v.Value("gnss_yaw_freeze_m", &c.gnss.yaw_freeze_m, 0.5, 10000.0);
  v.Choice("gnss_fusion", &c.gnss.fusion,
           {{"filter", GnssFusion::kFilter}, {"paper", GnssFusion::kPaper}});
  v.Value("gnss_bias_tau_fixed_s", &c.gnss.bias_tau_fixed_s, 0.01, 3600.0);
  v.Value("gnss_bias_tau_float_s", &c.gnss.bias_tau_float_s, 0.01, 3600.0);
  v.Value("gnss_bias_tau_single_s", &c.gnss.bias_tau_single_s, 0.01, 3600.0);
  v.Value("gnss_bias_fraction", &c.gnss.bias_fraction, 0.0, 0.99);
  v.Value("gnss_latency_sigma_s", &c.gnss.latency_sigma_s, 0.0, 2.0);
  v.Value("gnss_gate_chi2", &c.gnss.gate_chi2, 1.0, 1e6);
  v.Value("gnss_adaptive_window", &c.gnss.adaptive_window, 1, 100000);
  v.Value("gnss_realign_s", &c.gnss.realign_s, 1.0, 1e5);
  v.Value("gnss_drift_scale_max", &c.gnss.drift_scale_max, 1.0, 1e6);
  v.Value("gnss_drift_scale_vertical_max", &c.gnss.drift_scale_vertical_max, 1.0, 1e6);
  v.Value("gnss_odometry_yaw_sigma_deg", &c.gnss.odometry_yaw_sigma_deg, 0.0, 30.0);
  v.Value("registration_drift_floor_m", &c.gnss.registration_drift_floor_m, 0.0, 10.0);
  v.Flag("gnss_gyro_heading", &c.gnss.gyro_heading);
  v.Flag("gnss_gravity_level", &c.gnss.gravity_level);
  v.Value("gnss_level_window_s", &c.gnss.level_window_s, 0.5, 600.0);
  v.Value("gnss_level_scale_max", &c.gnss.level_scale_max, 1.0, 1e6);
  v.Value("imu_calibration_s", &c.imu.calibration_s, 0.5, 30.0);
  v.Value("imu_max_gap_s", &c.imu.max_gap_s, 0.001, 10.0);
  v.Value("imu_max_horizontal_accel_mps2", &c.imu.max_horizontal_accel_mps2, 0.1, 1000.0);
  v.Value("gravity_mps2", &c.imu.gravity_mps2, 9.7, 9.9);
  v.Value("imu_gyro_noise_density_dps_rthz", &c.imu.gyro_noise_density_dps_rthz, 0.0, 10.0);
  v.Value("imu_gyro_bias_instability_dph", &c.imu.gyro_bias_instability_dph, 0.0, 36000.0);
  v.Value("imu_gyro_scale_error_ppm", &c.imu.gyro_scale_error_ppm, 0.0, 1e5);
  v.Value("imu_accel_noise_density_ug_rthz", &c.imu.accel_noise_density_ug_rthz, 0.0, 1e5);
  v.Value("imu_accel_bias_sigma_mg", &c.imu.accel_bias_sigma_mg, 0.0, 1000.0);
  v.Value("accel_bias_max_mps2", &c.observer.accel_bias_max_mps2, 0.0, 50.0);
  v.Value("gyro_bias_max_radps", &c.observer.gyro_bias_max_radps, 0.0, 10.0);
  v.Value("self_box_m", &c.map.self_box_m, 0.0, 5.0);
  v.Value("min_range_m", &c.map.min_range_m, 0.0, 100.0);
  v.Value("max_range_m", &c.map.max_range_m, 1.0, 500.0);
  v.Value("voxel_size_m", &c.map.voxel_size_m, 0.05, 5.0);
  v.Value("max_points_per_voxel", &c.map.max_points_per_voxel, 1, 100);
  v.Value("deskew_bin_s", &c.map.deskew_bin_s, 1e-6, 0.1);
  v.Value("icp_max_iterations", &c.icp.max_iterations, 1, 500);
  v.Value("icp_convergence", &c.icp.convergence, 1e-9, 1.0);
  v.Value("initial_threshold_m", &c.icp.initial_threshold_m, 0.01, 10.0);
  v.Value("range_noise_m", &c.icp.range_noise_m, 0.0, 5.0);
  v.Value("min_correspondences", &c.icp.min_correspondences, 3, 100000);
  v.Flag("ground_plane_residual", &c.icp.ground_plane_residual);
  v.Section("ground", [&] {
    v.Value("cell_m", &c.ground.cell_m, 0.1, 10.0);
    v.Value("band_m", &c.ground.band_m, 0.01, 2.0);
    v.Value("min_depth_m", &c.ground.min_depth_m, 0.0, 10.0);
    v.Value("step_m", &c.ground.step_m, 0.01, 5.0);
    v.Value("normal_cell_m", &c.ground.normal_cell_m, 0.5, 50.0);
    v.Value("max_tilt_deg", &c.ground.max_tilt_deg, 0.0, 89.0);
  });
  v.Flag("parallel", &c.icp.parallel);
  v.Value("gamma1", &c.observer.gamma1, 0.0, 100.0);
  v.Value("gamma2", &c.observer.gamma2, 0.0, 100.0);
  v.Value("gamma3", &c.observer.gamma3, 0.0, 100.0);
  v.Value("gamma4", &c.observer.gamma4, 0.0, 100.0);
  v.Value("gamma5", &c.observer.gamma5, 0.0, 100.0);
  v.Value("keyframe_distance_m", &c.map.keyframe_distance_m, 0.5, 100.0);
  v.Value("keyframe_rotation_deg", &c.map.keyframe_rotation_deg, 1.0, 180.0);
  v.Flag("map_every_scan", &c.map.every_scan);
}

}  // namespace fusion
