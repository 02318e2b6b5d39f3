// Error-aware GNSS fusion: drift, alignment, bias and latency in one Kalman filter
// (fusion/gnss_filter.h explains the model and its references).
#include "fusion/gnss_filter.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "common/units.h"

namespace fusion {
namespace {

// Index of each block of the state.
constexpr int kTg = 0;
constexpr int kPsiG = 3;
constexpr int kTc = 4;
constexpr int kPsiC = 7;
constexpr int kB = 8;
constexpr int kL = 11;
constexpr int kPsiE = 12;
constexpr int kTilt = 13;  // (roll, pitch) of the track

Eigen::Matrix3d Yaw(double psi) {
  return Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()).matrix();
}

// d(R(psi) p)/d psi = S R(psi) p with S the generator of a rotation about z.
Eigen::Vector3d YawDerivative(const Eigen::Vector3d& rotated) {
  return {-rotated.y(), rotated.x(), 0.0};
}

// Vertical error of a GNSS solution, relative to its horizontal one. Assumption: 2 (the
// vertical dilution of precision of an elevation-masked sky is about twice the horizontal one,
// Groves 2013 sec. 9.4.3; the simulator's receiver model uses the same ratio).
constexpr double kVerticalRatio = 2.0;

Eigen::Matrix3d AxisVariance(double sigma_h_m) {
  const double h = sigma_h_m * sigma_h_m;
  return Eigen::Vector3d(h, h, kVerticalRatio * kVerticalRatio * h).asDiagonal();
}

}  // namespace

const char* ToString(GnssDecision d) {
  switch (d) {
    case GnssDecision::kAccepted:
      return "accepted";
    case GnssDecision::kRejectedInnovation:
      return "innovation_chi2";
    case GnssDecision::kRejectedDisplacement:
      return "displacement_chi2";
  }
  return "accepted";
}

GnssFilter::GnssFilter(const GnssFilterConfig& config) : config_(config) {}

void GnssFilter::Initialize(double t_s) {
  x_.setZero();
  P_.setZero();
  alignment_prior_ = AxisVariance(config_.alignment_sigma_m);
  P_.block<3, 3>(kTg, kTg) = alignment_prior_;
  P_(kPsiG, kPsiG) = config_.alignment_sigma_rad * config_.alignment_sigma_rad;
  P_(kL, kL) = config_.latency_sigma_s * config_.latency_sigma_s;
  // psi_c starts at 0 exactly (W is the body frame at the start; it grows by the drift), psi_e
  // by the calibration's prior.
  P_(kPsiE, kPsiE) = config_.odometry_yaw_sigma_rad * config_.odometry_yaw_sigma_rad;
  P_(kTilt, kTilt) = P_(kTilt + 1, kTilt + 1) = P_(kPsiE, kPsiE);
  t_s_ = t_s;
  status_ = GnssStatus::kNone;
  have_previous_ = false;
  initialized_ = true;
}

void GnssFilter::AddDrift(const Eigen::Matrix4d& cov_local, const Eigen::Vector3d& p_odom) {
  if (!initialized_) return;
  // A drift (dt, dpsi) about the output position q = R(psi_c) p + t_c: t_c' = t_c + R(psi_c) dt -
  // dpsi S R(psi_c) p, psi_c' = psi_c + dpsi.
  const Eigen::Matrix3d Rc = Yaw(x_(kPsiC));
  Eigen::Matrix4d G = Eigen::Matrix4d::Zero();
  G.topLeftCorner<3, 3>() = Rc;
  G.block<3, 1>(0, 3) = -YawDerivative(Rc * TrackRotation() * p_odom);
  G(3, 3) = 1.0;
  P_.block<4, 4>(kTc, kTc) += drift_scale_ * (G * cov_local * G.transpose());
}

void GnssFilter::PropagateBias(double t_s, GnssStatus status, double sigma_m) {
  const int s = static_cast<int>(status);
  const Eigen::Matrix3d stationary = config_.bias_fraction * AxisVariance(sigma_m);
  if (status != status_) {
    // A new solution type: its bias is a new process.
    x_.segment<3>(kB).setZero();
    P_.block<3, kN>(kB, 0).setZero();
    P_.block<kN, 3>(0, kB).setZero();
    P_.block<3, 3>(kB, kB) = stationary;
    status_ = status;
    have_previous_ = false;
    mean_innovation_.setZero();
  } else {
    const double dt = std::max(0.0, t_s - t_s_);
    const double phi = std::exp(-dt / config_.bias_tau_s[static_cast<std::size_t>(s)]);
    x_.segment<3>(kB) *= phi;
    P_.block<3, kN>(kB, 0) *= phi;
    P_.block<kN, 3>(0, kB) *= phi;
    P_.block<3, 3>(kB, kB) += (1.0 - phi * phi) * stationary;
  }
  t_s_ = t_s;
}

Eigen::Vector3d GnssFilter::Predict(const Eigen::Vector3d& p,
                                    const Eigen::Vector3d& lever,
                                    const Eigen::Vector3d& v,
                                    Eigen::Matrix<double, 3, kN>* H) const {
  const Eigen::Matrix3d Rg = Yaw(x_(kPsiG));
  const Eigen::Matrix3d Rc = Yaw(x_(kPsiC));
  const Eigen::Matrix3d Re = TrackRotation();
  // D turns the body track, not the lever arm (it is carried by the attitude).
  const Eigen::Vector3d body_turned = Re * (p - lever);
  const Eigen::Vector3d in_c = body_turned + lever;
  const Eigen::Vector3d q = Rc * in_c + x_.segment<3>(kTc);
  const Eigen::Vector3d v_w = Rg * Rc * Re * v;
  H->setZero();
  H->block<3, 3>(0, kTg).setIdentity();
  H->col(kPsiG) = YawDerivative(Rg * q);
  H->block<3, 3>(0, kTc) = Rg;
  H->col(kPsiC) = Rg * YawDerivative(Rc * in_c);
  // The track's yaw: its Jacobian taken as a left perturbation (z x D b) at the current D, exact
  // at D = I and off by second order for the small angles of a calibration error.
  H->col(kPsiE) = Rg * Rc * YawDerivative(body_turned);
  // The tilt's columns stay 0: the fixes' height does not enter the track's roll and pitch
  // (gnss_filter.h), only the straight windows' climb does.
  H->block<3, 3>(0, kB).setIdentity();
  H->col(kL) = -v_w;
  return Rg * q + x_.segment<3>(kTg) + x_.segment<3>(kB) - v_w * x_(kL);
}

void GnssFilter::AdaptDrift(const Eigen::Vector3d& y, const Eigen::Matrix3d& S) {
  const int n = std::max(1, config_.adaptive_window);
  mean_innovation_ += (y - mean_innovation_) / n;
  const double t = (2.0 * n - 1.0) * mean_innovation_.dot(S.ldlt().solve(mean_innovation_));
  if (!std::isfinite(t)) return;
  if (t > config_.gate_chi2) {
    drift_scale_ = std::min(config_.drift_scale_max, 1.05 * drift_scale_);
  } else if (t < 3.0) {
    drift_scale_ = std::max(1.0, 0.995 * drift_scale_);
  }
}

void GnssFilter::Adapt(GnssStatus status, double nis) {
  const auto s = static_cast<std::size_t>(status);
  // Per-DoF NIS of the white part; a rejected fix counts at most at the gate.
  const double per_dof = std::min(nis, config_.gate_chi2) / 3.0;
  const double alpha = 1.0 / std::max(1, config_.adaptive_window);
  nis_mean_[s] += alpha * (per_dof - nis_mean_[s]);
  inflation_[s] = std::clamp(nis_mean_[s], 1.0, config_.adaptive_max);
}

GnssDecision GnssFilter::Update(double t_s,
                                const Eigen::Vector3d& z,
                                const Eigen::Vector3d& p_odom,
                                const Eigen::Vector3d& v_world,
                                GnssStatus status,
                                double sigma_m,
                                const Eigen::Matrix3d& reg_cov,
                                const Eigen::Vector3d& lever_odom) {
  PropagateBias(t_s, status, sigma_m);
  const auto s = static_cast<std::size_t>(status);
  const Eigen::Matrix3d white_raw = (1.0 - config_.bias_fraction) * AxisVariance(sigma_m) + reg_cov;
  const Eigen::Matrix3d white = inflation_[s] * (white_raw - reg_cov) + reg_cov;
  Eigen::Matrix<double, 3, kN> H;
  const Eigen::Vector3d y = z - Predict(p_odom, lever_odom, v_world, &H);
  const Eigen::Matrix3d HPHt = H * P_ * H.transpose();
  const Eigen::Matrix3d S = HPHt + white;
  const Eigen::LDLT<Eigen::Matrix3d> S_ldlt = S.ldlt();
  last_nis_ = y.dot(S_ldlt.solve(y));
  // The adaptive factor learns from the NIS without its own inflation.
  Adapt(status, y.dot((HPHt + white_raw).ldlt().solve(y)));
  AdaptDrift(y, S);
  if (!std::isfinite(last_nis_) || last_nis_ > config_.gate_chi2) {
    if (!rejecting_) {
      rejecting_ = true;
      reject_start_s_ = t_s;
    } else if (t_s - reject_start_s_ > config_.realign_s && y.allFinite()) {
      Realign(y);
    }
    return GnssDecision::kRejectedInnovation;
  }
  rejecting_ = false;

  // Displacement test against the previous accepted fix of this status: the fix's displacement
  // against the odometry's, both carried into the GNSS-aligned frame by the current state.
  const Eigen::Matrix3d M = Yaw(x_(kPsiG)) * Yaw(x_(kPsiC)) * TrackRotation();
  if (have_previous_ && t_s - prev_t_s_ <= config_.displacement_window_s) {
    const double phi = std::exp(-(t_s - prev_t_s_) / config_.bias_tau_s[s]);
    const Eigen::Matrix3d bias_change =
        2.0 * (1.0 - phi) * config_.bias_fraction * AxisVariance(sigma_m);
    const Eigen::Matrix3d D = white + Eigen::Matrix3d::Identity() * prev_white_var_ + bias_change;
    const Eigen::Vector3d d = (z - prev_z_) - M * (p_odom - prev_p_odom_);
    const double chi2 = d.dot(D.ldlt().solve(d));
    if (!std::isfinite(chi2) || chi2 > config_.gate_chi2)
      return GnssDecision::kRejectedDisplacement;
  }

  // Kalman update (Joseph form, valid for any gain). The track's rotation D is a consider
  // state of the fixes (Schmidt-Kalman filter: S. F. Schmidt 1966; D. Simon, Optimal State
  // Estimation, Wiley 2006): they use its value and uncertainty, but only the straight windows
  // move it. The fixes see D's yaw apart from psi_c only through the antenna's lever arm
  // (0.15 m horizontally), so a float bias that changes at a U-turn, where the lever reverses,
  // would read as track yaw at 1/0.15 rad per metre (field, seed 1: 0.111 -> 0.098 m).
  Eigen::Matrix<double, kN, 3> K = P_ * H.transpose() * S_ldlt.solve(Eigen::Matrix3d::Identity());
  K.middleRows<3>(kPsiE).setZero();
  Correct<3>(K, H, white, y);

  have_previous_ = true;
  prev_t_s_ = t_s;
  prev_z_ = z;
  prev_p_odom_ = p_odom;
  prev_white_var_ = white.diagonal().maxCoeff();
  return GnssDecision::kAccepted;
}

bool GnssFilter::ScalarUpdate(const Vec& h, double y, double r) {
  const double s = h.dot(P_ * h) + r;
  if (!(s > 0.0) || !std::isfinite(y) || y * y / s > config_.course_gate_chi2) return false;
  Correct<1>(P_ * h / s, h.transpose(), Eigen::Matrix<double, 1, 1>(r),
             Eigen::Matrix<double, 1, 1>(y));
  return true;
}

template <int M>
void GnssFilter::Correct(const Eigen::Matrix<double, kN, M>& K,
                         const Eigen::Matrix<double, M, kN>& H,
                         const Eigen::Matrix<double, M, M>& R,
                         const Eigen::Matrix<double, M, 1>& y) {
  x_ += K * y;
  const Mat I_KH = Mat::Identity() - K * H;
  P_ = I_KH * P_ * I_KH.transpose() + K * R * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
}

bool GnssFilter::UpdateCourse(const CourseSample& c) {
  // The non-holonomic constraint of a straight window (gnss_filter.h): crab = -psi_e + n and
  // climb = -(sin h roll - cos h pitch) + n, n the vehicle's own crab and climb over the window.
  // The chi^2 gates drop a window with a real sideslip or an unmodelled manoeuvre (a reversal)
  // instead of turning the track by it.
  if (!initialized_) return false;
  Vec h = Vec::Zero();
  h(kPsiE) = -1.0;
  const bool crab_ok = ScalarUpdate(h, c.crab_rad - h.dot(x_), c.crab_sigma_rad * c.crab_sigma_rad);
  (crab_ok ? course_updates_ : course_rejected_)++;
  h.setZero();
  h(kTilt) = -std::sin(c.heading_rad);
  h(kTilt + 1) = std::cos(c.heading_rad);
  if (!ScalarUpdate(h, c.climb_rad - h.dot(x_), c.climb_sigma_rad * c.climb_sigma_rad)) {
    ++course_rejected_;
  }
  return crab_ok;
}

void GnssFilter::Realign(const Eigen::Vector3d& y) {
  P_.block<3, kN>(kTg, 0).setZero();
  P_.block<kN, 3>(0, kTg).setZero();
  P_.block<3, 3>(kTg, kTg) = alignment_prior_;
  P_.block<3, 3>(kTc, kTc) += y.squaredNorm() * Eigen::Matrix3d::Identity();
  rejecting_ = false;
  have_previous_ = false;
  ++realignments_;
}

Eigen::Isometry3d GnssFilter::Correction() const {
  Eigen::Isometry3d C = Eigen::Isometry3d::Identity();
  C.linear() = Yaw(x_(kPsiC));
  C.translation() = x_.segment<3>(kTc);
  return C;
}

Eigen::Isometry3d GnssFilter::Output(const Eigen::Isometry3d& T_odom_body) const {
  // C D T D^-1 with D the track's rotation about the odometry origin: the track turns by D, the
  // attitude is conjugated (for a level vehicle and a yaw-only D, unchanged).
  const Eigen::Matrix3d Re = TrackRotation();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Re * T_odom_body.linear() * Re.transpose();
  T.translation() = Re * T_odom_body.translation();
  return Correction() * T;
}

Eigen::Vector3d GnssFilter::OutputVelocity(const Eigen::Vector3d& v_odom) const {
  return Yaw(x_(kPsiC)) * TrackRotation() * v_odom;
}

Eigen::Matrix3d GnssFilter::TrackRotation() const {
  return (Eigen::AngleAxisd(x_(kTilt), Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(x_(kTilt + 1), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(x_(kPsiE), Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

namespace {

// The body's roll and the elevation of its forward axis (rad), in the gravity-levelled odometry
// frame.
Eigen::Vector2d BodyTilt(const Eigen::Matrix3d& R) {
  return {std::atan2(R(2, 1), R(2, 2)), std::atan2(R(2, 0), R.col(0).head<2>().norm())};
}

}  // namespace

void CourseWindow::Start(const Eigen::Vector3d& p, const Eigen::Matrix3d& R, double heading_rad) {
  started_ = true;
  p0_ = p;
  h0_ = heading_rad;
  dh_min_ = dh_max_ = 0.0;
  tilt_min_ = tilt_max_ = BodyTilt(R);
  forward_sum_ = R.col(0);
}

bool CourseWindow::Add(const GnssFilterConfig& config,
                       const Eigen::Vector3d& p,
                       const Eigen::Matrix3d& R,
                       CourseSample* sample) {
  const auto wrap = [](double a) { return std::remainder(a, 2.0 * glio::units::kPi); };
  const Eigen::Vector3d forward = R.col(0);
  const double heading = std::atan2(forward.y(), forward.x());
  const double dh = started_ ? wrap(heading - h0_) : 0.0;
  dh_min_ = std::min(dh_min_, dh);
  dh_max_ = std::max(dh_max_, dh);
  if (!started_ || dh_max_ - dh_min_ > config.course_max_turn_rad) {
    // A new window here: the first sample, or the window turned (its crab would be the lever's).
    Start(p, R, heading);
    return false;
  }
  const Eigen::Vector2d tilt = BodyTilt(R);
  tilt_min_ = tilt_min_.cwiseMin(tilt);
  tilt_max_ = tilt_max_.cwiseMax(tilt);
  forward_sum_ += forward;
  const Eigen::Vector3d d = p - p0_;
  const double horizontal = d.head<2>().norm();
  if (horizontal < config.course_window_m) return false;
  // The chord against the mean forward axis of the window's samples (once per sweep, at a
  // steady speed about evenly spaced along it); the next window starts here.
  const Eigen::Vector3d& f = forward_sum_;
  sample->heading_rad = std::atan2(f.y(), f.x());
  sample->crab_rad = wrap(std::atan2(d.y(), d.x()) - sample->heading_rad);
  sample->climb_rad = std::atan2(d.z(), horizontal) - std::atan2(f.z(), f.head<2>().norm());
  // The lever's sway by the window's roll (crab) and pitch (climb) spread (gnss_filter.h).
  const Eigen::Vector2d sway = config.course_lever_m * (tilt_max_ - tilt_min_) / horizontal;
  sample->crab_sigma_rad = std::hypot(config.course_sigma_rad, sway.x());
  sample->climb_sigma_rad = std::hypot(config.course_sigma_rad, sway.y());
  Start(p, R, heading);
  return true;
}

Eigen::Isometry3d GnssFilter::AlignmentCorrection() const {
  Eigen::Isometry3d A = Eigen::Isometry3d::Identity();
  A.linear() = Yaw(x_(kPsiG));
  A.translation() = x_.segment<3>(kTg);
  return A.inverse();
}

}  // namespace fusion
