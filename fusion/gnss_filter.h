// Error-aware GNSS fusion of the GLIO core (beyond the paper; the paper's direct weighting is kept
// as `fusion.gnss_fusion: paper`).
//
// Why. The paper fuses each fix as an independent measurement (Eq. 7 prior and the observer
// input). Under canopy a float or single solution is off by a bias that changes over tens of
// seconds (float ambiguities converge slowly, multipath changes with the geometry: Groves,
// Principles of GNSS, Inertial, and Multisensor Integrated Navigation Systems, 2nd ed. 2013,
// sec. 9.3-9.4 and 10.4), so ten fixes a second are not ten pieces of evidence: fused as
// independent, the estimate follows the bias and GNSS makes LiDAR-inertial odometry worse.
//
// What. LiDAR-inertial odometry runs in its own frame O exactly as mode lio (registration,
// observer, maps). The published pose is T_W = C T_O, where C = (yaw psi_c, translation t_c) is the
// estimated odometry drift; C starts at the identity and its covariance grows only when drift can
// arise: at each keyframe, by the registration covariance of that keyframe (fusion/registration.h),
// so a direction the orchard does not constrain (along a row of identical trees) drifts, and is
// corrected, faster than a direction it constrains. This is the map -> odom split of ROS REP 105
// (a continuous odometry frame, a globally corrected one). A Kalman filter estimates C together
// with
//   - a correction (psi_g, t_g) of T_W_G, the ENU -> world alignment: constant, uncertain by the
//     first fixes' errors (fusion/gnss.h gives its initial value);
//   - the receiver's bias b_s of each solution status s (single, float, fixed): first-order
//     Gauss-Markov per axis, correlation time and stationary deviation per status, a fix seeing
//     its own status's. A float bias does not carry into a fixed solution, but each runs through
//     time whichever status is reported: a fixed solution's error is the differential residual
//     of the atmosphere, the orbits and the multipath at that place and time (Groves 2013 sec.
//     10.4), there before and after a few seconds of float; and an RTK engine's float solution
//     is its Kalman filter, which runs every epoch, the fixed one that filter with the integer
//     ambiguities resolved (RTKLIB 2.4.2, src/rtkpos.c, relpos(): the float state updated every
//     epoch, the fixed solution resolved from it by LAMBDA). Reset at each status change, the
//     first fixed fix after a float stretch was split between a fresh bias and the state
//     (false_fix, seed 10: glio 0.054 -> 0.040 m with the biases kept);
//   - the fix latency L (constant): the fix is where the antenna was L seconds earlier, z shifted
//     by -v L; observable from speed changes and turns only. At a constant velocity -v L is a
//     constant offset along the motion, which the fixes cannot tell from the odometry's drift
//     along it (t_c) and the receiver's bias, and at a cruise its changes are a speed ripple of a
//     few cm/s, which the odometry's own errors along the motion outweigh: fused with the
//     positions, L fell from the alignment's 0.074 s to 0.041 s over field's first row (seed 1, the
//     receiver's latency 0.11 s; the published pose 0.07 m behind the truth in the GNSS frame). So
//     L is a consider state of the fixes (as psi_e is, Fuse) and has updates of its own
//     (UpdateLatency): the change of a fix's innovation over a displacement window, where the
//     velocity changed by latency_min_dv_mps or more, is -(v_1 - v_0) L plus the two fixes'
//     white noise and the bias's change (the offsets and slow drifts cancel);
//   - the track yaw psi_e (constant): the yaw of the odometry's track against its own heading.
//     A LiDAR-body yaw calibration error D makes scan-to-map odometry estimate D^-1 T D instead
//     of T (the map is built in the mis-calibrated frame): the positions turn by psi_e about the
//     start, the heading does not (yaw rotations commute). psi_c cannot model it (it turns the
//     heading as well), and fixes alone cannot tell psi_e from psi_g: both turn the track.
//   - the track's roll and pitch (constant): the same conjugation by the mount's roll and pitch
//     error tilts the track (field preset: -0.3 deg pitch sank it 0.5 m over 100 m, lio and
//     glio alike). The vertical half of the non-holonomic constraint observes it: the track's
//     slope over a straight window against the body's pitch (levelled by gravity). The fixes'
//     height does not enter it: under canopy it is off by twice the horizontal error for tens
//     of seconds (float, single) and sees the roll only over the few metres the track spans
//     across the rows (with it, the standard orchard's float fixes gave the track a false
//     0.14 deg roll, its rotation ATE 0.02 -> 0.15 deg, seed 1). With psi_e they make the
//     track's rotation D = Rx Ry Rz(psi_e).
// Measurement (antenna, W through the initial alignment): z = R(psi_g) q + t_g + b - v L + n,
// q = R(psi_c) (D p_O + l_O) + t_c, p_O the odometry's body position, l_O the lever arm
// R_O t_body_antenna, n white with the fix's white variance times an adaptive factor.
// The track's yaw against the heading (UpdateCourse): a wheeled vehicle moves along its heading
// (the non-holonomic constraint, Dissanayake et al., IEEE Trans. Robot. Autom. 17(5):731, 2001),
// so over a straight window of the odometry's body track the course minus the mean heading is
// -psi_e plus the vehicle's residual crab. The fixes give the track's whole rotation
// psi_g + psi_c + psi_e (the GNSS track against the odometry's), this constraint its share
// psi_e, so GNSS observes the heading psi_g + psi_c, and T_W_G (psi_g) stays consistent with the
// body heading of W rather than with the turned track. The GNSS course itself (fix displacement
// against the heading) is not fused separately: it is the same fix displacements the position
// updates already use plus this constraint, and would count them twice.
// Fault detection: the innovation chi^2 test against the prediction (3 DoF, 99.9 %), and the
// displacement test (the sec. 2.5 rho check, generalised): the fix's displacement over the last
// second against the odometry's, chi^2 against their white noise and the bias change, since the
// previous accepted fix of its status (a jump) and since the previous one received (a stream
// whose error changes by decimetres from fix to fix under a status that claims centimetres, and
// wanders into the innovation gate). Fixes that pass both after a rejected one are held until
// their stream has passed both for one displacement window: fused then, in order, dropped if one
// fails first. Rejected fixes are counted with their reason.
// Re-alignment: fixes rejected without a break for `realign_s` mean that the prediction, not the
// receiver, is wrong: the odometry drifted more than its covariance said, or a wrong fix was
// once accepted into T_W_G. The T_W_G correction returns to its prior and the drift covariance
// grows by the innovation, and the next fixes decide between them.
// Adaptive noise (innovation-based adaptive estimation, Mohamed & Schwarz, J. Geodesy 73:193,
// 1999):
//   - per status, over the last `adaptive_window` fixes, the mean normalised innovation squared
//     of the innovations' spread about their running mean inflates the white variance when it
//     exceeds 1, and relaxes back;
//   - the running mean itself (AdaptDrift), over four correlation times of the status's bias
//     (there the bias state cannot hide a persistent error): the innovations of a consistent
//     filter are white, so the mean has the covariance sum w_k^2 S_k (w_k its weights, S_k each
//     fix's own innovation covariance). A mean past the chi^2 gate (horizontal 2 DoF, vertical 1
//     DoF, apart) is an error the model calls impossible, slow and not explained by the bias: the
//     odometry drifts faster than its registration covariance says (the covariance of ICP is known
//     to be optimistic: Brossard et al., ICRA 2020). That axis's drift noise is then scaled up
//     (x1.05 per fix, at most drift_scale_max, drift_scale_vertical_max) and relaxes (x0.995 per
//     consistent fix) back to 1: the horizontal scale on t_c's x and y, the vertical one on t_c's
//     height only. The levelling and psi_c keep the registration's own covariance: a persistent
//     vertical innovation can be the receiver's as well (NLOS multipath in a fixed solution, which
//     the bias model does not know), and turning the attitude by it tilts every published pose
//     (field preset, seed 6, with the levelling scaled too: rotation ATE 0.19 -> 1.0 deg; with the
//     height alone 0.15 deg). Only accepted RTK-fixed fixes teach it: a false fix or a multipath
//     jump is gated out first, and a float or single solution's error is neither small enough nor
//     the model's Gauss-Markov process (ambiguities converging after a status change), so it would
//     raise the scale with no drift at all and glio would follow it (dense_canopy, seed 1: 0.044 ->
//     0.108 m; false_fix: 0.012 -> 0.051 m when rejected fixes counted).
// Levelling (the roll and pitch of C, beyond the paper): W is levelled by gravity at the start,
// but the odometry frame can tilt after it, the map and every later pose with it, when the
// registration's roll and pitch are weak: a 16-beam scan on bumpy ground (vlp16 and vineyard,
// seed 2: lio's attitude 0.4 deg off in pitch from the first 10 m on, its track climbing 0.5 m
// over an 80 m row and sinking back on the next). The levelling grows by the registration's
// roll and pitch covariance at each keyframe (not by the adaptive scale: see above), and the
// fixes' heights correct it; the output turns by it, positions and attitude. It differs from the
// track's tilt above, which tilts the track and not the attitude.
// Gyro heading (UpdateHeading, GnssFilterConfig::gyro_heading; the odometry's Config turns it
// on): the fixes see the track's whole rotation psi_g + psi_c + psi_e and cannot tell a heading
// drift of the odometry (psi_c) from T_W_G's yaw (psi_g); their split follows the priors, and the
// registration's yaw covariance can be optimistic by ten times (vineyard, seed 5: lio's heading
// missed a real 0.2 deg turn over 1.5 s as the filter started while claiming 0.02 deg, psi_g took
// the turn, and glio's track stayed turned by 0.1 deg, 2.3x the error of GNSS alone). The gyro
// alone (fusion/gyro_heading.h) sees the turn: its heading minus the odometry's is psi_c + e_g,
// e_g the gyro's heading error, which the filter carries with its residual bias b_g and scale
// error s_g (e_g' = e_g + b_g dt + s_g dyaw, the angle and bias random walks as process noise).
// It is compared at each keyframe, where a registration's heading error becomes the map's and so
// psi_c's drift. Its change since the last comparison is gated (the gyro's error over a few
// seconds is small where its whole error since the calibration is not): a change past the gate
// that the next comparison confirms grows psi_c's drift variance by the excess; one it does not
// is a fault of that sweep (a mis-stamped sweep in a turn) and is dropped. An IMU gap restarts
// the reference at the published heading (RestartGyro); the odometry skips sweeps in a turn. It
// rests on the static calibration's bias; config.h has the figures.
// Accelerometer levelling (UpdateLevel, GnssFilterConfig::gravity_level; the odometry's Config
// turns it on): the fixes' heights see the levelling only as a height error growing over the
// distance driven, and hardly at all across a few metres of rows (roll), while a 16-beam
// odometry in narrow rows tilts by tenths of a degree within seconds (vineyard, seed 7: lio
// 0.2-0.9 deg off in roll and pitch, its track sinking 0.43 m over 80 m, its registrations
// claiming hundredths). Gravity sees the tilt directly: over a window, the odometry's specific
// force turned into its frame against the second difference of its positions is g e_z turned by
// the frame's tilt, for any motion (fusion/gravity_level.h; windows that turn are dropped, where
// a time offset would read as tilt). Its errors: the accelerometer's white noise, the positions'
// error and the horizontal bias, which the static calibration took for tilt (W is off level by
// -b / g turned by the calibration's heading) and which turns with the body: two states (body
// x, y), correlated with the levelling from the start, told apart from it when the heading
// changes. A window past the gate is held out until the next confirms it (as the heading's);
// the levelling's drift noise is scaled by what the windows see of it (covariance matching), a
// scale no receiver error can raise, since the windows know nothing of GNSS; the scaled tilt is
// a tilt about the sensor where it happened, as the registration's own (AddDrift).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "common/units.h"
#include "fusion/gravity_level.h"
#include "fusion/types.h"

namespace fusion {

struct GnssFilterConfig {
  // Per status (index GnssStatus: single 1, float 2, fixed 3): correlation time of the bias, s.
  std::array<double, 4> bias_tau_s{1.0, 60.0, 20.0, 5.0};
  // Fraction of a fix's variance that is the slowly varying bias (the rest is white).
  double bias_fraction = 0.9;
  double latency_sigma_s = 0.1;      // prior 1-sigma of the fix latency
  double latency_mean_s = 0.0;       // its prior mean (the track alignment's estimate)
  double alignment_sigma_m = 1.0;    // prior 1-sigma of the T_W_G translation correction
  double alignment_sigma_rad = 0.1;  // prior 1-sigma of its yaw correction
  // Prior 1-sigma of the odometry track's rotation D against the body attitude (an extrinsic
  // rotation error), per axis; 0 keeps D at the identity.
  double odometry_yaw_sigma_rad = 0.0;
  // The course window (CourseWindow): a straight stretch of the odometry's body track at least
  // this long whose heading stays within course_max_turn_rad, and the 1-sigma of the vehicle's
  // crab and climb over it. The body origin sits a lever r from the wheels' no-slip contact, so
  // over a window of length d its chord differs from the contact's by (R_end - R_start) r, at
  // most |r| dA / d for an attitude change dA (rigid-body kinematics). With |r| <= course_lever_m
  // (an assumption: the body origin within a small orchard vehicle's length of its axle, 1 m),
  // the heading's 1 deg over 5 m bounds the crab by 0.2 deg, taken as the 1-sigma floor (the
  // tyres' sideslip on a straight, level row is far smaller: Dissanayake et al. 2001). On rough
  // ground the body also rolls and pitches: the spread of its roll over the window sways the
  // origin sideways (crab), the spread of its pitch lifts it (climb), each adding
  // course_lever_m * spread / d in quadrature (CourseSample's sigmas). The climb's other error,
  // the chassis pitch averaging the ground over its wheelbase so that the mean pitch differs
  // from the chord's slope by the end pitches' difference times wheelbase / d, is inside the
  // same term for a wheelbase within the lever. (bumpy, 0.15 m bumps every 4 m, seed 1: the one
  // window that stays straight gets 0.90 deg for its crab and 1.96 deg for its climb.)
  double course_window_m = 5.0;
  double course_max_turn_rad = 1.0 * glio::units::kDegToRad;
  double course_sigma_rad = 0.2 * glio::units::kDegToRad;
  double course_lever_m = 1.0;
  double course_gate_chi2 = 10.83;  // chi^2(1 DoF) at 99.9 %
  double gate_chi2 = 16.27;         // chi^2(3 DoF) at 99.9 %
  double displacement_window_s = 1.0;
  // The latency's windows (UpdateLatency) need a velocity change of at least this much. Below
  // it the latency's signature (dv L: 2 cm at 0.2 m/s and 0.11 s) is under what the odometry's
  // own errors over a window put into the change of the innovation: with every window at a
  // cruise's speed ripple taken, L fell from 0.077 to 0.072 s over field's first row (seed 1,
  // the receiver's latency 0.11 s; to 0.050 s from a prior of 0.026 s instead of the
  // alignment's 0.008 s), with 0.2 m/s it holds there and rises to 0.085 s over the headland
  // turn. The start from rest, stops and turns pass.
  double latency_min_dv_mps = 0.2;
  int adaptive_window = 50;
  double realign_s = 60.0;
  // Largest adaptive scales of the drift noise (AdaptDrift), horizontal (t_c's x and y) and
  // vertical (t_c's height); 1 turns that scale off. The odometry's Config
  // (fusion.gnss_drift_scale_max, fusion.gnss_drift_scale_vertical_max) sets 1000 and 1 and says
  // why.
  double drift_scale_max = 1.0;
  double drift_scale_vertical_max = 1.0;
  double drift_gate_chi2_2dof = 13.82;  // chi^2(2 DoF) at 99.9 %: the horizontal mean innovation
  double drift_gate_chi2_1dof = 10.83;  // chi^2(1 DoF) at 99.9 %: the vertical one
  double adaptive_max = 100.0;          // largest inflation of the white variance
  // The gyro's heading as a reference for psi_c (UpdateHeading): false leaves psi_c to the fixes
  // alone. The gyro's error model, z axis: angle random walk (white rate noise), the residual
  // bias after the static calibration and its in-run random walk, and the scale-factor error
  // (a fraction); the odometry's Config (imu.gyro_*) sets them from a data sheet.
  bool gyro_heading = false;
  double gyro_noise_density_radps_rthz = 0.0;
  double gyro_bias_sigma_radps = 0.0;
  double gyro_bias_walk_radps2_rthz = 0.0;
  double gyro_scale_sigma = 0.0;
  // The accelerometer's tilt of the odometry frame as a reference for the levelling
  // (UpdateLevel): false leaves the levelling to the fixes' heights. The horizontal
  // accelerometer bias's prior 1-sigma after the static calibration (which takes it for tilt),
  // and gravity; the odometry's Config (imu.accel_*) sets them.
  bool gravity_level = false;
  double accel_bias_sigma_mps2 = 0.0;
  double gravity_mps2 = 9.80665;
  double level_gate_chi2 = 13.82;  // chi^2(2 DoF) at 99.9 %
  // Largest adaptive scale of the levelling's drift noise (UpdateLevel); 1 turns it off.
  double level_scale_max = 1.0;
};

// kHeld: the fix passed both gates after a rejected one, less than one displacement window
// before (GnssFilterConfig::displacement_window_s); it is fused, with the fixes held after it,
// when its stream has passed both gates for that window, and dropped (counted in held_dropped())
// when one fails first (GnssFilter::Update).
enum class GnssDecision { kAccepted, kRejectedInnovation, kRejectedDisplacement, kHeld };
const char* ToString(GnssDecision d);

// What a straight window of the odometry's body track says (rad): its course minus its mean
// heading (crab) and its slope minus its mean pitch (climb), the window's mean heading, and the
// 1-sigma of each (GnssFilterConfig::course_sigma_rad and the window's own attitude spread).
struct CourseSample {
  double crab_rad = 0.0;
  double climb_rad = 0.0;
  double heading_rad = 0.0;
  double crab_sigma_rad = 0.0;
  double climb_sigma_rad = 0.0;
};

// Straight windows of the odometry's body track for GnssFilter::UpdateCourse: fed the body's
// position and attitude (odometry frame) once per sweep, it returns true and the window's
// CourseSample when the body has moved course_window_m horizontally with the heading within
// course_max_turn_rad; a window that turns more starts again.
class CourseWindow {
 public:
  bool Add(const GnssFilterConfig& config,
           const Eigen::Vector3d& p_odom_m,
           const Eigen::Matrix3d& R_odom_body,
           CourseSample* sample);

 private:
  void Start(const Eigen::Vector3d& p, const Eigen::Matrix3d& R, double heading_rad);
  bool started_ = false;
  Eigen::Vector3d p0_ = Eigen::Vector3d::Zero();
  double h0_ = 0.0;
  double dh_min_ = 0.0;
  double dh_max_ = 0.0;
  // Extremes of the body's roll and pitch in the window (rad).
  Eigen::Vector2d tilt_min_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d tilt_max_ = Eigen::Vector2d::Zero();
  Eigen::Vector3d forward_sum_ = Eigen::Vector3d::Zero();
};

class GnssFilter {
 public:
  // t_g(3) psi_g t_c(3) psi_c, the receiver's bias of each status (single, float, fixed: 3
  // each), L psi_e tilt(2) level(2), the gyro heading's error, bias and scale error (e_g, b_g,
  // s_g), and the accelerometer's horizontal bias (body x, y).
  static constexpr int kN = 28;
  using Vec = Eigen::Matrix<double, kN, 1>;
  using Mat = Eigen::Matrix<double, kN, kN>;

  explicit GnssFilter(const GnssFilterConfig& config = {});
  bool initialized() const { return initialized_; }
  const GnssFilterConfig& config() const { return config_; }
  // Starts the filter (the first fix after T_W_G's yaw is known).
  void Initialize(double t_s);
  // Drift of the odometry at a keyframe: `cov_local` is the covariance of (t, roll, pitch, yaw)
  // of the keyframe's registration with the rotation about the sensor at `p_odom` (the odometry
  // frame).
  void AddDrift(const Eigen::Matrix<double, 6, 6>& cov_local, const Eigen::Vector3d& p_odom);
  // One fix: z the antenna in W through the initial alignment, p_odom the odometry's antenna at
  // the fix time, v_world its velocity, sigma_m the fix's 1-sigma (reported, floored by status),
  // reg_cov the registration's translation covariance (white odometry noise), lever_odom the
  // antenna's lever arm R_O t_body_antenna in the odometry frame (psi_e turns p_odom - lever_odom).
  GnssDecision Update(double t_s,
                      const Eigen::Vector3d& z,
                      const Eigen::Vector3d& p_odom,
                      const Eigen::Vector3d& v_world,
                      GnssStatus status,
                      double sigma_m,
                      const Eigen::Matrix3d& reg_cov,
                      const Eigen::Vector3d& lever_odom = Eigen::Vector3d::Zero());
  // The non-holonomic constraint of a straight window (CourseWindow): crab = -psi_e + n, and
  // climb = -(sin h roll - cos h pitch) of the track + n (h the heading). Each passes its own
  // chi^2 gate; true if the crab did.
  bool UpdateCourse(const CourseSample& sample);
  // The gyro heading reference (GnssFilterConfig::gyro_heading). StartGyro, right after
  // Initialize: the gyro has integrated `dt_s` and turned `dyaw_rad` since the static calibration
  // (where its heading error is 0) and the odometry's heading has drifted by `drift_yaw_var`
  // (rad^2, its registrations' yaw variance over the keyframes so far) about `p_odom`.
  void StartGyro(double dt_s, double dyaw_rad, double drift_yaw_var, const Eigen::Vector3d& p_odom);
  // The gyro heading's error over `dt_s` in which it turned `dyaw_rad`: e_g += b_g dt + s_g dyaw,
  // the angle random walk and the bias walk.
  void PropagateGyro(double dt_s, double dyaw_rad);
  // z = the gyro's heading minus the odometry's (rad) = psi_c + e_g + n, var(n) = r (the
  // registration's yaw variance). The innovation's change since the last z used is chi^2-gated
  // against what psi_c's drift and the gyro's error can have added: past the gate it is held out
  // (counted in heading_rejected()); if the next z agrees with it, it was a heading drift of the
  // odometry that its registration covariance did not admit, and psi_c's variance grows by the
  // excess before that update (heading_drifts()). Returns whether z was used.
  bool UpdateHeading(double z_rad, double r);
  // A gap in the gyro's integration: its heading restarts at the published one (e_g = -the
  // error of psi_c), its bias and scale error kept. Returns the reference's new heading offset
  // to add to the odometry's heading: psi_c.
  double RestartGyro();
  // The accelerometer levelling reference (GnssFilterConfig::gravity_level). StartLevel, right
  // after Initialize: the static calibration levelled W at attitude R_calib with the
  // accelerometer's horizontal bias taken for tilt (so the levelling error then is -b / g turned
  // by R_calib, correlated with the bias state), and the odometry's roll and pitch have drifted
  // by `drift_tilt_var` (rad^2, its registrations' variance over the keyframes so far).
  void StartLevel(const Eigen::Matrix3d& R_calib, const Eigen::Vector2d& drift_tilt_var);
  // A window's tilt (fusion/gravity_level.h): z = (-e_y, e_x) + Rbar_xy b / g, e the published
  // attitude's tilt error (the levelling, and the track's rotation D conjugating the attitude).
  // chi^2-gated (2 DoF); past the gate it is held out (level_rejected()), and if the next window
  // agrees with it the odometry frame tilted by more than its registrations admitted: the
  // levelling's variance grows by the excess, as a drift about p_odom (the sensor in the
  // odometry frame), before that update (level_drifts()). Returns
  // whether z was used.
  bool UpdateLevel(const LevelSample& sample, const Eigen::Vector3d& p_odom);

  // C: odometry frame -> W (without psi_e): R_c = Rx(level roll) Ry(level pitch) Rz(psi_c), t_c.
  Eigen::Isometry3d Correction() const;
  // The published pose of an odometry pose: C D T D^-1, D the yaw psi_e about the body origin
  // (positions turn by psi_c + psi_e, the heading by psi_c).
  Eigen::Isometry3d Output(const Eigen::Isometry3d& T_odom_body) const;
  // The published velocity of an odometry velocity (the track's rotation).
  Eigen::Vector3d OutputVelocity(const Eigen::Vector3d& v_odom) const;
  // The correction of T_W_G: the GNSS-aligned W (z) -> W.
  Eigen::Isometry3d AlignmentCorrection() const;
  const Vec& x() const { return x_; }
  const Mat& P() const { return P_; }
  double last_nis() const { return last_nis_; }
  double inflation(GnssStatus s) const { return inflation_[static_cast<int>(s)]; }
  double latency_s() const { return x_(kL); }
  double track_yaw_rad() const { return x_(kPsiE); }
  // 1-sigma of T_W_G's yaw psi_g: the start heading in ENU (W is the body frame at the start).
  double frame_yaw_sigma_rad() const { return std::sqrt(P_(kPsiG, kPsiG)); }
  // The track's roll and pitch (rotations about W's x and y through the odometry origin).
  Eigen::Vector2d track_tilt_rad() const { return x_.segment<2>(kTilt); }
  // The levelling error of the odometry frame (C's roll and pitch about W's x and y).
  Eigen::Vector2d level_rad() const { return x_.segment<2>(kLevel); }
  int course_updates() const { return course_updates_; }
  int course_rejected() const { return course_rejected_; }
  // Latency windows fused (UpdateLatency).
  int latency_updates() const { return latency_updates_; }
  // Held fixes (GnssDecision::kHeld) their stream confirmed (fused) and did not (dropped).
  int held_confirmed() const { return held_confirmed_; }
  int held_dropped() const { return held_dropped_; }
  int realignments() const { return realignments_; }
  int heading_updates() const { return heading_updates_; }
  int heading_drifts() const { return heading_drifts_; }
  int heading_rejected() const { return heading_rejected_; }
  int level_updates() const { return level_updates_; }
  int level_drifts() const { return level_drifts_; }
  int level_rejected() const { return level_rejected_; }
  double level_scale() const { return level_scale_; }
  // The accelerometer's horizontal bias (body x, y; m/s^2) as estimated.
  Eigen::Vector2d accel_bias_mps2() const { return x_.segment<2>(kBa); }
  // The gyro's residual z bias (rad/s) as estimated.
  double gyro_bias_radps() const { return x_(kBg); }
  // The adaptive scales of the horizontal and the vertical drift (AdaptDrift); the larger.
  const Eigen::Vector2d& drift_scales() const { return drift_scale_; }
  double drift_scale() const { return drift_scale_.maxCoeff(); }
  // The bias of the status of the latest fix (zero before the first).
  Eigen::Vector3d bias() const {
    return status_ == GnssStatus::kNone ? Eigen::Vector3d::Zero()
                                        : Eigen::Vector3d(x_.segment<3>(BiasIndex(status_)));
  }

 private:
  // Index of each block of the state.
  static constexpr int kTg = 0;
  static constexpr int kPsiG = 3;
  static constexpr int kTc = 4;
  static constexpr int kPsiC = 7;
  static constexpr int kB = 8;  // the biases: single, float, fixed
  static constexpr int kL = 17;
  static constexpr int kPsiE = 18;
  static constexpr int kTilt = 19;   // (roll, pitch) of the track
  static constexpr int kLevel = 21;  // (roll, pitch) of C: the odometry frame's levelling error
  static constexpr int kEg = 23;     // the gyro heading's error, its residual bias and scale error
  static constexpr int kBg = 24;
  static constexpr int kSg = 25;
  static constexpr int kBa = 26;  // the accelerometer's horizontal bias (body x, y)
  // The bias block of a status other than none.
  static constexpr int BiasIndex(GnssStatus s) { return kB + 3 * (static_cast<int>(s) - 1); }
  Eigen::Vector3d Predict(const Eigen::Vector3d& p_odom,
                          const Eigen::Vector3d& lever_odom,
                          const Eigen::Vector3d& v_world,
                          GnssStatus status,
                          Eigen::Matrix<double, 3, kN>* H) const;
  // Every status's bias to t_s (a status's first fix starts its process); returns the time since
  // the last fix.
  double PropagateBias(double t_s, GnssStatus status, double sigma_m);
  void Adapt(GnssStatus status, double nis);
  void AdaptDrift(double dt_s,
                  GnssStatus status,
                  const Eigen::Vector3d& innovation,
                  const Eigen::Matrix3d& S);
  void Realign(const Eigen::Vector3d& innovation);
  // A scalar measurement y = h x + n, var r (y: the innovation), chi^2(1)-gated.
  bool ScalarUpdate(const Vec& h, double innovation, double r);
  // x += K y and the Joseph-form covariance (valid for any gain K) of a measurement with noise R.
  template <int M>
  void Correct(const Eigen::Matrix<double, kN, M>& K,
               const Eigen::Matrix<double, M, kN>& H,
               const Eigen::Matrix<double, M, M>& R,
               const Eigen::Matrix<double, M, 1>& y);
  // D: Rx(roll) Ry(pitch) Rz(psi_e) of the track.
  Eigen::Matrix3d TrackRotation() const;
  // R_c: Rx Ry (the levelling) Rz(psi_c) of the correction C.
  Eigen::Matrix3d CorrectionRotation() const;

  GnssFilterConfig config_;
  bool initialized_ = false;
  Vec x_ = Vec::Zero();
  Mat P_ = Mat::Zero();
  double t_s_ = 0.0;
  GnssStatus status_ = GnssStatus::kNone;
  // Per status: the 1-sigma of its latest fix (0: none yet, its bias not started).
  std::array<double, 4> bias_sigma_m_{0.0, 0.0, 0.0, 0.0};
  std::array<double, 4> inflation_{1.0, 1.0, 1.0, 1.0};
  std::array<double, 4> nis_mean_{1.0, 1.0, 1.0, 1.0};
  double last_nis_ = 0.0;
  bool rejecting_ = false;
  double reject_start_s_ = 0.0;
  int realignments_ = 0;
  int course_updates_ = 0;
  int course_rejected_ = 0;
  int latency_updates_ = 0;
  int heading_updates_ = 0;
  int heading_drifts_ = 0;
  int heading_rejected_ = 0;
  int level_updates_ = 0;
  int level_drifts_ = 0;
  int level_rejected_ = 0;
  // A levelling window past the gate, held out until the next (its innovation and covariance).
  bool level_pending_ = false;
  Eigen::Vector2d level_pending_y_ = Eigen::Vector2d::Zero();
  Eigen::Matrix2d level_pending_S_ = Eigen::Matrix2d::Zero();
  // The adaptive scale of the levelling's drift noise, the levelling's variance (trace) after
  // the last levelling update, and the unscaled drift variance added since.
  double level_scale_ = 1.0;
  double level_post_var_ = 0.0;
  double level_drift_var_ = 0.0;
  // Heading comparisons (UpdateHeading): the last one used (its residual after the update) and
  // one past the gate held out until the next (its innovation and excess variance), each with
  // h P h then and its white variance.
  struct HeadingMark {
    double y = 0.0;
    double hph = 0.0;
    double r = 0.0;
  };
  bool UseHeading(const Vec& h, double y, double r);
  bool have_heading_ = false;
  HeadingMark heading_used_mark_;
  bool heading_pending_ = false;
  HeadingMark heading_pending_mark_;
  double heading_pending_excess_ = 0.0;
  Eigen::Vector2d drift_scale_ = Eigen::Vector2d::Ones();
  Eigen::Vector3d mean_innovation_ = Eigen::Vector3d::Zero();
  // The covariance of mean_innovation_ for white innovations: sum of w_k^2 S_k over its fixes.
  Eigen::Matrix3d mean_cov_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d alignment_prior_ = Eigen::Matrix3d::Identity();
  // Displacement test (Update): a fix of the current status, its odometry position and its
  // white variance.
  struct FixMark {
    bool valid = false;
    double t_s = 0.0;
    Eigen::Vector3d z = Eigen::Vector3d::Zero();
    Eigen::Vector3d p_odom = Eigen::Vector3d::Zero();
    double white_var = 0.0;
  };
  // The previous accepted fix of the current status, and the previous one received (whatever
  // the decision).
  FixMark accepted_mark_;
  FixMark received_mark_;
  // A fix held until its stream confirms it (GnssDecision::kHeld): its mark (what the
  // displacement test compares, the held stream's first fix included) and the rest of Update's
  // arguments.
  struct HeldFix {
    FixMark mark;
    double dt_s = 0.0;
    Eigen::Vector3d v_world = Eigen::Vector3d::Zero();
    GnssStatus status = GnssStatus::kNone;
    double sigma_m = 0.0;
    Eigen::Matrix3d reg_cov = Eigen::Matrix3d::Zero();
    Eigen::Vector3d lever = Eigen::Vector3d::Zero();
  };
  void Fuse(const HeldFix& f);
  // The latency from the change of the innovation between f and the fused fix of its status a
  // displacement window before it (gnss_filter.h); called by Fuse after each fix.
  void UpdateLatency(const HeldFix& f);
  // The fused fix the next latency window starts from (mark.valid false: none yet).
  HeldFix latency_mark_;
  // The white part of a fix's variance (the reported one's share that is not the bias) with the
  // registration's covariance: after the status's adaptive inflation, and before it in *raw.
  Eigen::Matrix3d WhiteVariance(GnssStatus status,
                                double sigma_m,
                                const Eigen::Matrix3d& reg_cov,
                                Eigen::Matrix3d* raw = nullptr) const;
  // The covariance of the status's bias change over dt_s (a fix of 1-sigma sigma_m).
  Eigen::Matrix3d BiasChange(double dt_s, GnssStatus status, double sigma_m) const;
  void DropHeld();
  std::vector<HeldFix> held_;  // in the order received
  int held_confirmed_ = 0;
  int held_dropped_ = 0;
};

}  // namespace fusion
