// Error-aware GNSS fusion: drift, alignment, bias and latency in one Kalman filter
// (fusion/gnss_filter.h explains the model and its references).
#include "fusion/gnss_filter.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>

#include "common/units.h"

namespace fusion {
namespace {

Eigen::Matrix3d Yaw(double psi) {
  return Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()).matrix();
}

// d(R(psi) p)/d psi = S R(psi) p with S the generator of a rotation about z.
Eigen::Vector3d YawDerivative(const Eigen::Vector3d& rotated) {
  return {-rotated.y(), rotated.x(), 0.0};
}

// The derivative of a rotated vector v by a small rotation about W's x, y and z (columns
// e_i x v = -[v]x e_i); column z is YawDerivative(v).
Eigen::Matrix3d RotationDerivative(const Eigen::Vector3d& v) {
  Eigen::Matrix3d d;
  d << 0.0, v.z(), -v.y(), -v.z(), 0.0, v.x(), v.y(), -v.x(), 0.0;
  return d;
}

// Rx(roll) Ry(pitch) Rz(yaw): the track's rotation D and the correction's R_c.
Eigen::Matrix3d RollPitchYaw(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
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
    case GnssDecision::kHeld:
      return "held";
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
  x_(kL) = config_.latency_mean_s;
  P_(kL, kL) = config_.latency_sigma_s * config_.latency_sigma_s;
  // psi_c and the levelling start at 0 exactly (W is the gravity-levelled body frame at the
  // start; they grow by the drift), psi_e by the calibration's prior.
  P_(kPsiE, kPsiE) = config_.odometry_yaw_sigma_rad * config_.odometry_yaw_sigma_rad;
  P_(kTilt, kTilt) = P_(kTilt + 1, kTilt + 1) = P_(kPsiE, kPsiE);
  t_s_ = t_s;
  status_ = GnssStatus::kNone;
  bias_sigma_m_.fill(0.0);
  accepted_mark_.valid = received_mark_.valid = latency_mark_.mark.valid = false;
  held_.clear();
  initialized_ = true;
}

void GnssFilter::AddDrift(const Eigen::Matrix<double, 6, 6>& cov_local,
                          const Eigen::Vector3d& p_odom) {
  if (!initialized_) return;
  // A drift (dt, dw) (dw = (roll, pitch, yaw), about W's axes) about the output position
  // q = R_c p + t_c: R_c' = (I + [dw]x) R_c, t_c' = t_c + R_c dt - dw x (R_c p), so the track
  // turns about q from here on (to first order in dw; R_c = Rx Ry Rz takes dw on its angles).
  const Eigen::Matrix3d Rc = CorrectionRotation();
  const Eigen::Vector3d q = Rc * TrackRotation() * p_odom;
  Eigen::Matrix<double, 6, 6> G = Eigen::Matrix<double, 6, 6>::Zero();
  G.topLeftCorner<3, 3>() = Rc;
  G.topRightCorner<3, 3>() = -RotationDerivative(q);
  G.bottomRightCorner<3, 3>().setIdentity();
  // The levelling's own scale (UpdateLevel, taught by the accelerometer alone, never by the
  // fixes) scales the registration's roll and pitch, before G: the tilt it did not claim is a
  // tilt about this sensor as well, and turns t_c with it, so a window that corrects it later
  // turns the track about where it tilted, not about the odometry origin. (Scaled after G, on
  // the levelling's variance alone, a correction moved t_c by 1 / sqrt(scale) of the lever: at
  // 75 m from the origin, vineyard seed 7, a window at 99.8 s took 1 mrad of pitch and dropped the
  // published height by 8 cm, where the fixes had it within 3 cm.)
  Eigen::Matrix<double, 6, 1> tilt_root = Eigen::Matrix<double, 6, 1>::Ones();
  tilt_root.segment<2>(3).setConstant(std::sqrt(level_scale_));
  const Eigen::Matrix<double, 6, 6> cov_tilt =
      tilt_root.asDiagonal() * cov_local * tilt_root.asDiagonal();
  // The adaptive scales of AdaptDrift: the horizontal one on t_c's x and y, the vertical one on
  // its height only; the levelling and the yaw keep the registration's own (gnss_filter.h: a
  // receiver's persistent vertical error must not tilt the published attitude). The scaled part
  // beyond the registration's is a drift of t_c alone, independent of the rotations: t_c's
  // variance is scale times its own, its covariance with psi_c and the levelling the lever's
  // (G's), so a later heading correction still turns the track about the sensor where the drift
  // happened. (Scaled with the rotations' coupling, as the rows of G cov G^T were, the coupling
  // grew by sqrt(scale), and a heading correction moved t_c by sqrt(scale) times the turn's
  // lever: vineyard, seeds 1, 7, 8 and 10 reach scales of 11-41.)
  Eigen::Matrix<double, 6, 6> Q = G * cov_tilt * G.transpose();
  const Eigen::Matrix2d horizontal = Q.topLeftCorner<2, 2>();
  Q.topLeftCorner<2, 2>() += (drift_scale_.x() - 1.0) * horizontal;
  Q(2, 2) *= drift_scale_.y();
  // The states of (t, roll, pitch, yaw): t_c, the levelling, psi_c.
  constexpr std::array<int, 6> idx{kTc, kTc + 1, kTc + 2, kLevel, kLevel + 1, kPsiC};
  P_(idx, idx) += Q;
  level_drift_var_ += (Q(3, 3) + Q(4, 4)) / level_scale_;
}

double GnssFilter::PropagateBias(double t_s, GnssStatus status, double sigma_m) {
  const double dt = std::max(0.0, t_s - t_s_);
  // Every status's bias runs through time, whichever status the receiver reports: each is a
  // property of the place and the time (gnss_filter.h, the receiver's bias), so a fixed solution
  // after a few seconds of float has the error it had before them, decayed by its correlation.
  for (const GnssStatus each : {GnssStatus::kSingle, GnssStatus::kFloat, GnssStatus::kFixed}) {
    const auto e = static_cast<std::size_t>(each);
    const bool started = bias_sigma_m_[e] > 0.0;
    if (!started && each != status) continue;  // not reported yet
    if (each == status) bias_sigma_m_[e] = sigma_m;
    const int b = BiasIndex(each);
    const Eigen::Matrix3d stationary = config_.bias_fraction * AxisVariance(bias_sigma_m_[e]);
    if (!started) {
      // The status's first fix: its bias starts as a new process.
      x_.segment<3>(b).setZero();
      P_.block<3, kN>(b, 0).setZero();
      P_.block<kN, 3>(0, b).setZero();
      P_.block<3, 3>(b, b) = stationary;
      continue;
    }
    const double phi = std::exp(-dt / config_.bias_tau_s[e]);
    x_.segment<3>(b) *= phi;
    P_.block<3, kN>(b, 0) *= phi;
    P_.block<kN, 3>(0, b) *= phi;
    P_.block<3, 3>(b, b) += (1.0 - phi * phi) * stationary;
  }
  if (status != status_) {
    // A new solution type: the displacement test and the running mean start again.
    status_ = status;
    accepted_mark_.valid = received_mark_.valid = false;
    DropHeld();
    mean_innovation_.setZero();
    mean_cov_.setZero();
  }
  t_s_ = t_s;
  return dt;
}

Eigen::Matrix3d GnssFilter::BiasChange(double dt_s, GnssStatus status, double sigma_m) const {
  // Of a stationary first-order Gauss-Markov process b, b(t + dt) - b(t) has the covariance
  // 2 (1 - exp(-dt / tau)) times the stationary one.
  const double phi =
      std::exp(-std::max(0.0, dt_s) / config_.bias_tau_s[static_cast<std::size_t>(status)]);
  return 2.0 * (1.0 - phi) * config_.bias_fraction * AxisVariance(sigma_m);
}

Eigen::Matrix3d GnssFilter::WhiteVariance(GnssStatus status,
                                          double sigma_m,
                                          const Eigen::Matrix3d& reg_cov,
                                          Eigen::Matrix3d* raw) const {
  const Eigen::Matrix3d white_raw = (1.0 - config_.bias_fraction) * AxisVariance(sigma_m) + reg_cov;
  if (raw != nullptr) *raw = white_raw;
  return inflation_[static_cast<std::size_t>(status)] * (white_raw - reg_cov) + reg_cov;
}

Eigen::Vector3d GnssFilter::Predict(const Eigen::Vector3d& p,
                                    const Eigen::Vector3d& lever,
                                    const Eigen::Vector3d& v,
                                    GnssStatus status,
                                    Eigen::Matrix<double, 3, kN>* H) const {
  const int b = BiasIndex(status);
  const Eigen::Matrix3d Rg = Yaw(x_(kPsiG));
  const Eigen::Matrix3d Rc = CorrectionRotation();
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
  // psi_c and the levelling as left perturbations of R_c (exact at zero tilt).
  const Eigen::Matrix3d dturned = Rg * RotationDerivative(Rc * in_c);
  H->col(kLevel) = dturned.col(0);
  H->col(kLevel + 1) = dturned.col(1);
  H->col(kPsiC) = dturned.col(2);
  // The track's yaw: its Jacobian taken as a left perturbation (z x D b) at the current D, exact
  // at D = I and off by second order for the small angles of a calibration error.
  H->col(kPsiE) = Rg * Rc * YawDerivative(body_turned);
  // The tilt's columns stay 0: the fixes' height does not enter the track's roll and pitch
  // (gnss_filter.h), only the straight windows' climb does.
  H->block<3, 3>(0, b).setIdentity();
  H->col(kL) = -v_w;
  return Rg * q + x_.segment<3>(kTg) + x_.segment<3>(b) - v_w * x_(kL);
}

void GnssFilter::AdaptDrift(double dt_s,
                            GnssStatus status,
                            const Eigen::Vector3d& y,
                            const Eigen::Matrix3d& S) {
  // The running mean has a time constant of kDriftWindowBiasTaus correlation times of the
  // status's bias. The mean of a Gauss-Markov process (autocovariance sigma^2 exp(-|t| / tau))
  // over T >> tau has the variance 2 sigma^2 tau / T (the integral of the autocovariance), as
  // white noise would, so the bias state cannot hide a persistent innovation there by sitting far
  // out in its stationary law, as it can over one tau (vineyard, seed 2: the vertical bias of
  // the fixed fixes at 5 sigma, taking half of lio's 0.5 m climb).
  constexpr double kDriftWindowBiasTaus = 4.0;
  // Only RTK fixed solutions teach the scales; the others let them relax. A fixed solution's
  // error is centimetres (Groves 2013, sec. 10.4), far below the drift it reveals; a float or
  // single one's is decimetres to metres and not the model's Gauss-Markov process (ambiguities
  // converging after a status change, multipath), so its innovations share a sign for tens of
  // seconds with no drift at all (dense_canopy, seed 1: the drift scale grew to 1000 on a float
  // period and glio followed it, 0.044 -> 0.108 m).
  if (status != GnssStatus::kFixed) {
    drift_scale_ = (0.995 * drift_scale_).cwiseMax(1.0);
    return;
  }
  const double tau = config_.bias_tau_s[static_cast<std::size_t>(status)];
  const double alpha = std::clamp(dt_s / (kDriftWindowBiasTaus * tau), 1e-4, 1.0);
  mean_innovation_ += alpha * (y - mean_innovation_);
  // Of white innovations, each with its own covariance S_k, this mean has the covariance
  // sum_k w_k^2 S_k (w_k its weights). The first fix after a gap (an outage, fixes rejected)
  // carries the weight dt / T and the gap's drift in its S; judged by the later fixes' smaller S,
  // as one matrix for the whole mean, that one fix's honest error read as a persistent one for a
  // whole window (faults, seed 10: after the 2 s false fix the next fix, 4.7 cm off at weight
  // 0.1, held the horizontal statistic above the gate for 7 s and the scale grew to 47 with no
  // drift; glio 0.025 -> 0.035 m).
  mean_cov_ = (1.0 - alpha) * (1.0 - alpha) * mean_cov_ + alpha * alpha * S;
  // The running mean's horizontal and vertical parts against their own marginal covariances
  // (the blocks of mean_cov_), each against chi^2 at 99.9 % for its degrees of freedom. Apart
  // because their drifts have different causes: the horizontal one the along-row slip and the
  // yaw, the vertical one the levelling of the odometry frame (a pitch error of the map turns the
  // track up or down, 16-beam vlp16 and vineyard: lio's track climbs 0.5 m over an 80 m row).
  const Eigen::Vector2d mh = mean_innovation_.head<2>();
  const double th = mh.dot(mean_cov_.topLeftCorner<2, 2>().ldlt().solve(mh));
  const double tv = mean_innovation_.z() * mean_innovation_.z() / mean_cov_(2, 2);
  // Grows past the gate, relaxes below the statistic's expectation (its degrees of freedom).
  const auto adapt = [&](double t, double gate, double dof, double max, double* scale) {
    if (!std::isfinite(t)) return;
    if (t > gate) {
      *scale = std::min(max, 1.05 * *scale);
    } else if (t < dof) {
      *scale = std::max(1.0, 0.995 * *scale);
    }
  };
  adapt(th, config_.drift_gate_chi2_2dof, 2.0, config_.drift_scale_max, &drift_scale_.x());
  adapt(tv, config_.drift_gate_chi2_1dof, 1.0, config_.drift_scale_vertical_max, &drift_scale_.y());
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
  // No solution, no position (the health check of fusion/gnss.h rejects it first).
  if (status == GnssStatus::kNone) return GnssDecision::kRejectedInnovation;
  const double dt_s = PropagateBias(t_s, status, sigma_m);
  Eigen::Matrix3d white_raw;
  const Eigen::Matrix3d white = WhiteVariance(status, sigma_m, reg_cov, &white_raw);
  Eigen::Matrix<double, 3, kN> H;
  const Eigen::Vector3d y = z - Predict(p_odom, lever_odom, v_world, status, &H);
  const Eigen::Matrix3d HPHt = H * P_ * H.transpose();
  const Eigen::Matrix3d S = HPHt + white;
  const Eigen::LDLT<Eigen::Matrix3d> S_ldlt = S.ldlt();
  last_nis_ = y.dot(S_ldlt.solve(y));
  // The white inflation learns from the innovations' spread about their running mean (without
  // its own inflation), the drift scales from that mean (AdaptDrift, accepted fixes only): a
  // drift the model lacks shows in the mean, and taken as white noise it would make the fixes
  // count less, the opposite of what it calls for.
  const Eigen::Vector3d spread = y - mean_innovation_;
  Adapt(status, spread.dot((HPHt + white_raw).ldlt().solve(spread)));
  const FixMark received = received_mark_;
  received_mark_ = FixMark{true, t_s, z, p_odom, white.diagonal().maxCoeff()};
  if (!std::isfinite(last_nis_) || last_nis_ > config_.gate_chi2) {
    if (!rejecting_) {
      rejecting_ = true;
      reject_start_s_ = t_s;
    } else if (t_s - reject_start_s_ > config_.realign_s && y.allFinite()) {
      Realign(y);
    }
    DropHeld();
    return GnssDecision::kRejectedInnovation;
  }
  rejecting_ = false;

  // Displacement test: the fix's displacement against the odometry's, both carried into the
  // GNSS-aligned frame by the current state, since the previous accepted fix of this status (a
  // jump) and since the previous one received, if that was rejected. A fault that keeps a
  // float's decimetre errors under a `fixed` status (a wrong integer fix over a float solution)
  // changes by decimetres from fix to fix against the few centimetres the status claims; it is
  // rejected while its innovation is large, and as the error wanders one fix can fall inside
  // the innovation gate, where the state's uncertainty after a float stretch is decimetres
  // (false_fix, seed 4: one such fix at 46.8 s, 0.34 m high, was taken into the levelling's
  // 2 mrad prior over a 46 m lever and tilted the track by 0.3 deg, glio 0.247 m). Against the
  // rejected fix 0.1 s before it, its 0.3 m change is what the status calls impossible (0.109 m
  // with this test: the stream's fixes that happen to agree with the one before still pass). The
  // cost: the first honest fix after a rejected one that differs from it by a jump waits for the
  // next.
  const Eigen::Matrix3d M = Yaw(x_(kPsiG)) * CorrectionRotation() * TrackRotation();
  const auto consistent = [&](const FixMark& since) {
    if (!since.valid || t_s - since.t_s > config_.displacement_window_s) return true;
    const Eigen::Matrix3d D = white + Eigen::Matrix3d::Identity() * since.white_var +
                              BiasChange(t_s - since.t_s, status, sigma_m);
    const Eigen::Vector3d d = (z - since.z) - M * (p_odom - since.p_odom);
    const double chi2 = d.dot(D.ldlt().solve(d));
    return std::isfinite(chi2) && chi2 <= config_.gate_chi2;
  };
  const bool received_rejected =
      received.valid && !(accepted_mark_.valid && accepted_mark_.t_s == received.t_s);
  // A held stream (below) is also tested against its first fix, over up to the whole window: a
  // wrong integer fix over a float solution keeps the float's error, which changes by decimetres
  // over a second (false_fix, seed 9: 0.28 m over 1.1 s, where fix to fix it changes by 2-3 cm),
  // against the centimetres of the status it claims. (Without this test seed 9 had a whole second
  // of that stream pass, 57.1-58.1 s, 0.55 m off across the row, where T_W_G's yaw left the state
  // uncertain by 0.2 m at 50 m from the start: glio 0.036 -> 0.109 m.)
  const bool hold_consistent = held_.empty() || consistent(held_.front().mark);
  if (!consistent(accepted_mark_) || (received_rejected && !consistent(received)) ||
      !hold_consistent) {
    DropHeld();
    return GnssDecision::kRejectedDisplacement;
  }
  const HeldFix current{received_mark_, dt_s, v_world, status, sigma_m, reg_cov, lever_odom};
  // Fixes that pass both gates after a rejected one are held until their stream has passed both
  // for one displacement window. A `fixed` stream whose error wanders by decimetres (a wrong
  // integer fix over a float solution) is rejected fix after fix, and now and then a few fixes
  // in a row fall inside both gates where the state is uncertain after a float stretch (10 cm in
  // height); fused, their height error is read as milliradians of the levelling over the lever
  // from where the filter started (false_fix, seed 9: one fix at 41.9 s, 0.30 m low with nis
  // 11.8, tilted the levelling by 4.8 mrad; seed 4: three at 47.1-47.3 s, 0.17-0.24 m high, nis
  // 3-14, by 3.6 mrad, glio 0.168 m). Fix to fix such a stream is consistent (its error changes
  // by centimetres in 0.1 s), so the displacement test passes it; its innovation wanders out of
  // the gate again within the window. An honest stream after a rejected fix waits one window and
  // is then fused whole: the window is the displacement test's, over which a fix's consistency
  // with the odometry is judged (a receiver at 1 Hz waits one fix).
  if (!held_.empty() && t_s - held_.back().mark.t_s > config_.displacement_window_s) {
    DropHeld();  // a gap in the fixes: not one stream
  }
  if (!held_.empty() || received_rejected) {
    // 1 us of slack: fix times are sums of sample periods.
    constexpr double kSlack_s = 1e-6;
    if (held_.empty() || t_s - held_.front().mark.t_s < config_.displacement_window_s - kSlack_s) {
      held_.push_back(current);
      return GnssDecision::kHeld;
    }
    // The stream has passed for the whole window: its held fixes are fused, in order, then this
    // one. A held fix meets the state as it is now: its bias propagated to this fix (the change
    // since counts as its white noise, Fuse), its drift the latest keyframe's.
    for (const HeldFix& f : held_) Fuse(f);
    held_confirmed_ += static_cast<int>(held_.size());
    held_.clear();
  }
  Fuse(current);
  accepted_mark_ = received_mark_;
  return GnssDecision::kAccepted;
}

void GnssFilter::DropHeld() {
  held_dropped_ += static_cast<int>(held_.size());
  held_.clear();
}

void GnssFilter::Fuse(const HeldFix& f) {
  // A held fix meets the bias as it is now (propagated to the latest fix): the bias's change
  // since the fix was taken counts as white noise of it (0 for a fix fused when it arrives).
  const Eigen::Matrix3d white = WhiteVariance(f.status, f.sigma_m, f.reg_cov) +
                                BiasChange(t_s_ - f.mark.t_s, f.status, f.sigma_m);
  Eigen::Matrix<double, 3, kN> H;
  const Eigen::Vector3d y = f.mark.z - Predict(f.mark.p_odom, f.lever, f.v_world, f.status, &H);
  const Eigen::Matrix3d S = H * P_ * H.transpose() + white;
  const Eigen::LDLT<Eigen::Matrix3d> S_ldlt = S.ldlt();

  // Only a fix both gates accepted teaches the drift scales: a fault (a false fix, a multipath
  // jump) must not turn the odometry's drift up and be followed.
  AdaptDrift(f.dt_s, f.status, y, S);

  // Kalman update (Joseph form, valid for any gain). The track's rotation D is a consider
  // state of the fixes (Schmidt-Kalman filter: S. F. Schmidt 1966; D. Simon, Optimal State
  // Estimation, Wiley 2006): they use its value and uncertainty, but only the straight windows
  // move it. The fixes see D's yaw apart from psi_c only through the antenna's lever arm
  // (0.15 m horizontally), so a float bias that changes at a U-turn, where the lever reverses,
  // would read as track yaw at 1/0.15 rad per metre (field, seed 1: 0.111 -> 0.098 m).
  Eigen::Matrix<double, kN, 3> K = P_ * H.transpose() * S_ldlt.solve(Eigen::Matrix3d::Identity());
  K.middleRows<3>(kPsiE).setZero();
  // The latency, too, is a consider state of the fixes' positions (gnss_filter.h): its own
  // windows move it.
  K.row(kL).setZero();
  Correct<3>(K, H, white, y);
  UpdateLatency(f);
}

void GnssFilter::UpdateLatency(const HeldFix& f) {
  // Windows of one status that do not overlap (each fix in one window at most, so no fix's white
  // noise counts twice), from the fused fix a displacement window before (10 % short of it: a
  // fix's stamp can fall a sample early) to one and a half (a fix or a few missing); a longer gap
  // starts a window at this fix.
  constexpr double kShortestWindows = 0.9;
  constexpr double kLongestWindows = 1.5;
  const double window_s = config_.displacement_window_s;
  if (latency_mark_.mark.valid && latency_mark_.status == f.status) {
    const double dt_s = f.mark.t_s - latency_mark_.mark.t_s;
    if (dt_s < kShortestWindows * window_s) return;
    const bool manoeuvre = (f.v_world - latency_mark_.v_world).norm() >= config_.latency_min_dv_mps;
    if (dt_s <= kLongestWindows * window_s && manoeuvre) {
      // Both innovations as the state predicts them now: their difference is Hd dx + the
      // fixes' white noise + the bias's change over the window, Hd the Jacobians' difference
      // (the offsets cancel, the latency's column is -(v_1 - v_0)).
      Eigen::Matrix<double, 3, kN> H1, H0;
      const HeldFix& m = latency_mark_;
      const Eigen::Vector3d y =
          (f.mark.z - Predict(f.mark.p_odom, f.lever, f.v_world, f.status, &H1)) -
          (m.mark.z - Predict(m.mark.p_odom, m.lever, m.v_world, m.status, &H0));
      const Eigen::Matrix<double, 3, kN> Hd = H1 - H0;
      const Eigen::Matrix3d R = WhiteVariance(f.status, f.sigma_m, f.reg_cov) +
                                WhiteVariance(m.status, m.sigma_m, m.reg_cov) +
                                BiasChange(dt_s, f.status, f.sigma_m);
      const Eigen::Matrix3d S = Hd * P_ * Hd.transpose() + R;
      const Eigen::LDLT<Eigen::Matrix3d> S_ldlt = S.ldlt();
      const double chi2 = y.dot(S_ldlt.solve(y));
      if (std::isfinite(chi2) && chi2 <= config_.gate_chi2) {
        // The fixes' positions have already moved the other states: the window moves L alone.
        Eigen::Matrix<double, kN, 3> K = Eigen::Matrix<double, kN, 3>::Zero();
        K.row(kL) = P_.row(kL) * Hd.transpose() * S_ldlt.solve(Eigen::Matrix3d::Identity());
        Correct<3>(K, Hd, R, y);
        ++latency_updates_;
      }
    }
  }
  latency_mark_ = f;  // f.mark.valid: every fused fix was received
}

void GnssFilter::StartGyro(double dt_s,
                           double dyaw_rad,
                           double drift_yaw_var,
                           const Eigen::Vector3d& p_odom) {
  if (!initialized_ || !config_.gyro_heading) return;
  // At the calibration's end the gyro's heading is W's (error 0); its bias is the calibration's
  // residual and its scale error the data sheet's, both constant over the run but for the bias
  // walk. dt_s and dyaw_rad are the whole integration so far, one step (exact: e_g is linear in
  // a constant b_g and s_g).
  P_.middleRows<3>(kEg).setZero();
  P_.middleCols<3>(kEg).setZero();
  x_.segment<3>(kEg).setZero();
  P_(kBg, kBg) = config_.gyro_bias_sigma_radps * config_.gyro_bias_sigma_radps;
  P_(kSg, kSg) = config_.gyro_scale_sigma * config_.gyro_scale_sigma;
  have_heading_ = false;
  heading_pending_ = false;
  PropagateGyro(dt_s, dyaw_rad);
  // The odometry's heading has drifted before the filter started (Initialize sets psi_c to 0
  // exactly, the fixes alone cannot see that drift apart from T_W_G's yaw); the gyro can.
  Eigen::Matrix<double, 6, 6> drift = Eigen::Matrix<double, 6, 6>::Zero();
  drift(5, 5) = std::max(0.0, drift_yaw_var);
  AddDrift(drift, p_odom);
}

void GnssFilter::PropagateGyro(double dt_s, double dyaw_rad) {
  if (!initialized_ || !config_.gyro_heading || !(dt_s >= 0.0) || !std::isfinite(dyaw_rad)) return;
  // e_g' = e_g + dt b_g + dyaw s_g: P' = F P F^T with F = I + dt e_Eg b_Bg^T + dyaw e_Eg e_Sg^T.
  Vec f = Vec::Zero();
  f(kBg) = dt_s;
  f(kSg) = dyaw_rad;
  x_(kEg) += f.dot(x_);
  const Vec Pf = P_ * f;
  P_.row(kEg) += Pf.transpose();
  P_.col(kEg) += Pf;
  P_(kEg, kEg) += f.dot(Pf);
  // The angle random walk (white rate noise N: N^2 dt of heading) and the bias walk K^2 dt.
  P_(kEg, kEg) +=
      config_.gyro_noise_density_radps_rthz * config_.gyro_noise_density_radps_rthz * dt_s;

  P_(kBg, kBg) += config_.gyro_bias_walk_radps2_rthz * config_.gyro_bias_walk_radps2_rthz * dt_s;
}

bool GnssFilter::UpdateHeading(double z_rad, double r) {
  if (!initialized_ || !config_.gyro_heading || !std::isfinite(z_rad) || !(r >= 0.0)) return false;
  Vec h = Vec::Zero();
  h(kPsiC) = 1.0;
  h(kEg) = 1.0;
  const double y = std::remainder(z_rad - h.dot(x_), 2.0 * glio::units::kPi);
  const double hph = h.dot(P_ * h);
  const double s = hph + r;
  if (!(s > 0.0)) return false;
  // The test is on the innovation's change since the last comparison used: over that span the
  // model's error grows by what psi_c drifted and the gyro erred (a few hundredths of a degree
  // over a few seconds), where the whole innovation carries the gyro's error since the
  // calibration (tenths), so a heading drift of the odometry the size of what its registration
  // claims shows here and not in y alone (vineyard, seed 5: lio's heading turned 0.2 deg in
  // 1.5 s against the gyro's 0.01 deg while its covariance said 0.02 deg). Its variance: the
  // growth of h P h since (the drift and the gyro's process noise, less what other updates
  // learnt) and both comparisons' white noise. The first comparison (and the first after a
  // restart) has y and S.
  // Past the gate the gyro, whose error the model bounds, and the odometry disagree by more
  // than either admits. It can be a fault of the sweep (a mis-stamped one: faults, seed 6, a
  // LiDAR clock 0.15 s behind in a turn read as a 1.9 deg heading error), so it is held out
  // until the next comparison: if that one agrees with it, the change persisted, the odometry's
  // heading drifted by it and its registration covariance did not admit it, so psi_c's variance
  // grows by the excess (covariance matching, Mohamed & Schwarz 1999) and the update follows the
  // gyro; if not, it was a fault and this one is tested on its own.
  struct Change {
    double d;  // the innovation's change
    double v;  // its variance
  };
  const auto change = [&](const HeadingMark& since) {
    return Change{y - since.y, std::max(0.0, hph - since.hph) + r + since.r};
  };
  if (heading_pending_) {
    heading_pending_ = false;
    const Change c = change(heading_pending_mark_);
    if (c.d * c.d <= config_.course_gate_chi2 * c.v) {
      P_(kPsiC, kPsiC) += heading_pending_excess_;
      ++heading_drifts_;
      return UseHeading(h, y, r);
    }
  }
  const Change c = have_heading_ ? change(heading_used_mark_) : Change{y, s};
  if (c.d * c.d > config_.course_gate_chi2 * c.v) {
    heading_pending_ = true;
    heading_pending_mark_ = HeadingMark{y, hph, r};
    heading_pending_excess_ = c.d * c.d - c.v;
    ++heading_rejected_;
    return false;
  }
  return UseHeading(h, y, r);
}

bool GnssFilter::UseHeading(const Vec& h, double y, double r) {
  const double hph = h.dot(P_ * h);
  const double s = hph + r;
  Correct<1>(P_ * h / s, h.transpose(), Eigen::Matrix<double, 1, 1>(r),
             Eigen::Matrix<double, 1, 1>(y));
  // The next comparison's reference: the residual left, y r / s, and h P h after, hph r / s.
  have_heading_ = true;
  heading_used_mark_ = HeadingMark{y * r / s, hph * r / s, r};
  ++heading_updates_;
  return true;
}

double GnssFilter::RestartGyro() {
  if (!initialized_ || !config_.gyro_heading) return 0.0;
  // The new reference is the published heading psi_O + psi_c: e_g = psi_c's estimate minus the
  // true correction, so its row is minus psi_c's (e_g + psi_c known exactly).
  x_(kEg) = 0.0;
  have_heading_ = false;
  heading_pending_ = false;
  P_.row(kEg) = -P_.row(kPsiC);
  P_.col(kEg) = -P_.col(kPsiC);
  P_(kEg, kEg) = P_(kPsiC, kPsiC);
  return x_(kPsiC);
}

namespace {

// The levelling measurement's map of a tilt e (about W's x, y) to z = (-e_y, e_x).
Eigen::Matrix2d TiltToLevelZ() {
  Eigen::Matrix2d m;
  m << 0.0, -1.0, 1.0, 0.0;
  return m;
}

}  // namespace

void GnssFilter::StartLevel(const Eigen::Matrix3d& R_calib, const Eigen::Vector2d& drift_tilt_var) {
  if (!initialized_ || !config_.gravity_level) return;
  // The calibration levelled W by the mean specific force, the bias with it: at rest
  // z = (-e_y, e_x) + R_xy b / g read 0 there, so the levelling error the correction must undo is
  // e = -M^-1 R_xy b / g (M = TiltToLevelZ, orthogonal), correlated with b through that map.
  const Eigen::Matrix2d M = TiltToLevelZ();
  const Eigen::Matrix2d A = -M.transpose() * R_calib.topLeftCorner<2, 2>() / config_.gravity_mps2;
  const double vb = config_.accel_bias_sigma_mps2 * config_.accel_bias_sigma_mps2;
  P_.middleRows<2>(kBa).setZero();
  P_.middleCols<2>(kBa).setZero();
  x_.segment<2>(kBa).setZero();
  P_.block<2, 2>(kBa, kBa) = vb * Eigen::Matrix2d::Identity();
  P_.block<2, 2>(kLevel, kBa) = vb * A;
  P_.block<2, 2>(kBa, kLevel) = vb * A.transpose();
  P_.block<2, 2>(kLevel, kLevel) += vb * A * A.transpose();
  // The odometry's tilt before the filter started (Initialize sets the levelling to 0 exactly).
  P_(kLevel, kLevel) += std::max(0.0, drift_tilt_var.x());
  P_(kLevel + 1, kLevel + 1) += std::max(0.0, drift_tilt_var.y());
  level_pending_ = false;
  level_scale_ = 1.0;
  level_post_var_ = P_.block<2, 2>(kLevel, kLevel).trace();
  level_drift_var_ = 0.0;
}

bool GnssFilter::UpdateLevel(const LevelSample& sample, const Eigen::Vector3d& p_odom) {
  if (!initialized_ || !config_.gravity_level || !sample.z.allFinite() || !(sample.r > 0.0) ||
      !sample.R_mean.allFinite()) {
    return false;
  }
  // The published attitude is R_c D R_O D^-1 (Output): to first order turned by
  // e = level + (I - Rbar) d (d the track's roll, pitch and yaw), Rbar the window's mean R_O.
  Eigen::Matrix<double, 3, kN> E = Eigen::Matrix<double, 3, kN>::Zero();
  E(0, kLevel) = 1.0;
  E(1, kLevel + 1) = 1.0;
  const Eigen::Matrix3d conj = Eigen::Matrix3d::Identity() - sample.R_mean;
  E.middleCols<2>(kTilt) = conj.leftCols<2>();
  E.col(kPsiE) = conj.col(2);
  Eigen::Matrix<double, 2, kN> H = TiltToLevelZ() * E.topRows<2>();
  H.middleCols<2>(kBa) = sample.R_mean.topLeftCorner<2, 2>() / config_.gravity_mps2;
  const Eigen::Vector2d y = sample.z - H * x_;
  const Eigen::Matrix2d R = sample.r * Eigen::Matrix2d::Identity();
  const Eigen::Matrix2d S = H * P_ * H.transpose() + R;
  const Eigen::LDLT<Eigen::Matrix2d> S_ldlt(S);
  if (S_ldlt.info() != Eigen::Success || !(S.determinant() > 0.0)) return false;
  const double nis = y.dot(S_ldlt.solve(y));
  // The levelling's drift as the windows see it (covariance matching of the process noise,
  // Mohamed & Schwarz 1999): E|y|^2 = tr(H P+ H^T) + 2 r + the drift since the last update, so
  // |y|^2 less the first two estimates that drift, and against the registrations' own since
  // then it is a scale of their roll and pitch covariance, averaged over kLevelScaleWindows
  // windows within [1, level_scale_max], held-out windows included (they are the ones that
  // show it). The registration's covariance is optimistic (Brossard
  // et al., ICRA 2020), most where the scan constrains the attitude least: a 16-beam scan in
  // narrow rows (vineyard, seed 7) tilts by tenths of a degree between windows 5 s apart where
  // it claims hundredths. The windows' attitude reference is the accelerometer, whose error the
  // model bounds: no receiver error can raise it.
  if (level_drift_var_ > 0.0 && config_.level_scale_max > 1.0) {
    constexpr double kLevelScaleWindows = 8.0;
    const double seen = y.squaredNorm() - level_post_var_ - 2.0 * sample.r;
    const double ratio = std::clamp(seen / level_drift_var_, 1.0, config_.level_scale_max);
    level_scale_ += (ratio - level_scale_) / kLevelScaleWindows;
  }
  // The next window's reference: the levelling's variance after this one (held out: unchanged).
  const auto mark = [this] {
    level_post_var_ = P_.block<2, 2>(kLevel, kLevel).trace();
    level_drift_var_ = 0.0;
  };
  // Past the gate the accelerometer, whose error the model bounds (its white noise, the
  // positions' error, the bias state), and the odometry's attitude disagree by more than either
  // admits. A window with an unflagged disturbance would say so once; the odometry frame tilting
  // by more than its registrations claim (a 16-beam scan in narrow rows: vineyard, seed 7, lio
  // 0.5 deg off in roll and pitch from the first 10 m while its covariance said hundredths) says
  // so again at the next window. Then the levelling's variance grows by the excess along the
  // innovation (covariance matching, Mohamed & Schwarz 1999), as a drift about the sensor's
  // position now (AddDrift: the frame tilted over the last windows, the track behind turns, the
  // position here does not), and the update follows the accelerometer; a window the next does
  // not confirm is dropped.
  bool confirmed = false;
  if (level_pending_) {
    level_pending_ = false;
    const Eigen::Vector2d d = y - level_pending_y_;
    const Eigen::Matrix2d C = S + level_pending_S_;
    confirmed = d.dot(C.ldlt().solve(d)) <= config_.level_gate_chi2;
  }
  if (nis > config_.level_gate_chi2 && !confirmed) {
    level_pending_ = true;
    level_pending_y_ = y;
    level_pending_S_ = S;
    ++level_rejected_;
    mark();
    return false;
  }
  Eigen::Matrix2d S_used = S;
  if (nis > config_.level_gate_chi2) {
    const Eigen::Vector2d u = y.normalized();
    const double excess = std::max(0.0, y.squaredNorm() - u.dot(S * u));
    const Eigen::Matrix2d M = TiltToLevelZ();
    Eigen::Matrix<double, 6, 6> drift = Eigen::Matrix<double, 6, 6>::Zero();
    drift.block<2, 2>(3, 3) = M.transpose() * (excess * u * u.transpose()) * M;
    AddDrift(drift, p_odom);
    S_used = H * P_ * H.transpose() + R;
    ++level_drifts_;
  }
  Eigen::Matrix<double, kN, 2> K = P_ * H.transpose() * S_used.inverse();
  // The track's rotation D is a consider state here, as for the fixes: its roll and pitch turn
  // the attitude by (I - Rbar) d, which flips with the heading as the bias's R b / g does, and
  // along rows nothing else sees the roll, so the windows would put the bias's flip into a
  // 1 deg prior (field, seed 2: the track's roll to 1.56 deg, rotation ATE 0.16 -> 0.67 deg).
  K.middleRows<3>(kPsiE).setZero();
  Correct<2>(K, H, R, y);
  mark();
  ++level_updates_;
  return true;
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
  accepted_mark_.valid = received_mark_.valid = false;
  ++realignments_;
}

Eigen::Isometry3d GnssFilter::Correction() const {
  Eigen::Isometry3d C = Eigen::Isometry3d::Identity();
  C.linear() = CorrectionRotation();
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
  return CorrectionRotation() * TrackRotation() * v_odom;
}

Eigen::Matrix3d GnssFilter::CorrectionRotation() const {
  return RollPitchYaw(x_(kLevel), x_(kLevel + 1), x_(kPsiC));
}

Eigen::Matrix3d GnssFilter::TrackRotation() const {
  return RollPitchYaw(x_(kTilt), x_(kTilt + 1), x_(kPsiE));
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
