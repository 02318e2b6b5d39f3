// Tests fusion/gnss_filter and the registration covariance (fusion/registration.h): a corridor's
// covariance is long along it; a constant GNSS bias is absorbed, not followed; a false fix is
// rejected and an honest one accepted; the adaptive noise grows with inconsistent fixes and
// relaxes; drift and a yaw error of the odometry are corrected from exact GNSS; a LiDAR mount yaw
// (the track turned, the heading not) is told apart from a heading error by the straight windows.
#include "fusion/gnss_filter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "common/units.h"
#include "fusion/registration.h"
#include "fusion/voxel_map.h"
#include "worlds/rng.h"

using glio::units::kDegToRad;

namespace fusion {
namespace {

using DriftCov = Eigen::Matrix<double, 6, 6>;

// Drift covariance of one keyframe: (t, roll, pitch, yaw) with these 1-sigmas.
DriftCov Drift(double sigma_t_m, double sigma_yaw_rad, double sigma_tilt_rad = 0.0) {
  DriftCov q = DriftCov::Zero();
  q.topLeftCorner<3, 3>().diagonal().setConstant(sigma_t_m * sigma_t_m);
  q(3, 3) = q(4, 4) = sigma_tilt_rad * sigma_tilt_rad;
  q(5, 5) = sigma_yaw_rad * sigma_yaw_rad;
  return q;
}

const Eigen::Matrix3d kRegCov = Eigen::Matrix3d::Identity() * 1e-6;

// A straight drive along x at 1 m/s, a fix every 0.1 s; `odom` maps the true antenna position to
// the odometry's, `gnss` to the fix; a keyframe drift every 5 m. Returns the last decision.
struct Drive {
  GnssFilter filter;
  double t = 0.0;
  int accepted = 0, rejected = 0;
  int confirmed_seen = 0, dropped_seen = 0;
  std::vector<GnssDecision> decisions;  // Update's, one per fix

  explicit Drive(const GnssFilterConfig& c = {}) : filter(c) { filter.Initialize(0.0); }

  template <class Odom, class Gnss>
  void Run(double duration_s,
           Odom odom,
           Gnss gnss,
           GnssStatus status,
           double sigma_m,
           const DriftCov& drift) {
    const double t_end = t + duration_s;
    for (; t < t_end - 1e-9; t += 0.1) {
      const Eigen::Vector3d truth(t, 0.0, 0.0);
      const GnssDecision d = filter.Update(
          t, gnss(t, truth), odom(truth), Eigen::Vector3d(1.0, 0.0, 0.0), status, sigma_m, kRegCov);
      decisions.push_back(d);
      // A held fix counts when its stream decides it (GnssDecision::kHeld).
      if (d != GnssDecision::kHeld) (d == GnssDecision::kAccepted ? accepted : rejected)++;
      accepted += filter.held_confirmed() - confirmed_seen;
      rejected += filter.held_dropped() - dropped_seen;
      confirmed_seen = filter.held_confirmed();
      dropped_seen = filter.held_dropped();
      if (std::fmod(t + 1e-6, 5.0) < 0.1) filter.AddDrift(drift, odom(truth));
    }
  }
  Eigen::Vector3d Output(const Eigen::Vector3d& p_odom) const {
    return filter.Correction() * p_odom;
  }
};

const auto kExact = [](double, const Eigen::Vector3d& p) -> Eigen::Vector3d { return p; };
const auto kPerfectOdometry = [](const Eigen::Vector3d& p) -> Eigen::Vector3d { return p; };

// Two smooth walls 4 m apart along x, densely sampled: translation along x is unconstrained.
TEST(RegistrationCovariance, CorridorIsLongAlongItAndShortAcross) {
  worlds::Rng rng(2);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 40000; ++i) {
    const float x = static_cast<float>(rng.Uniform(-20.0, 20.0));
    const float z = static_cast<float>(rng.Uniform(0.0, 3.0));
    const float n = static_cast<float>(rng.Normal(0.0, 0.005));
    pts.emplace_back(x, (i % 2 == 0 ? 2.0f : -2.0f) + n, z);
  }
  VoxelMap map(0.5, 20);
  map.AddPoints(pts);
  std::vector<Eigen::Vector3f> scan;
  for (int i = 0; i < 4000; ++i) {
    const float x = static_cast<float>(rng.Uniform(-15.0, 15.0));
    const float z = static_cast<float>(rng.Uniform(0.2, 2.8));
    const float n = static_cast<float>(rng.Normal(0.0, 0.005));
    scan.emplace_back(x, (i % 2 == 0 ? 2.0f : -2.0f) + n, z);
  }
  const Eigen::Matrix<double, 6, 6> cov = RegistrationCovariance(
      scan, map, Eigen::Isometry3d::Identity(), 0.3, Eigen::Vector3d(0, 0, 1.5), 1e-4, false);
  const double sx = std::sqrt(cov(0, 0)), sy = std::sqrt(cov(1, 1));
  EXPECT_LT(sy, 0.005);
  EXPECT_GT(sx, 20.0 * sy) << "sx " << sx << " sy " << sy;

  // Posts every 2 m along the walls constrain x as well.
  std::vector<Eigen::Vector3f> posts = pts;
  std::vector<Eigen::Vector3f> scan_posts = scan;
  for (int k = -10; k <= 10; ++k) {
    for (int j = 0; j < 200; ++j) {
      const double a = rng.Uniform(0.0, 6.283185307179586);
      const Eigen::Vector3f p(static_cast<float>(2.0 * k + 0.1 * std::cos(a)),
                              static_cast<float>(1.5 + 0.1 * std::sin(a)),
                              static_cast<float>(rng.Uniform(0.0, 3.0)));
      posts.push_back(p);
      if (std::abs(k) <= 7 && j % 4 == 0) scan_posts.push_back(p);
    }
  }
  VoxelMap map_posts(0.5, 20);
  map_posts.AddPoints(posts);
  const Eigen::Matrix<double, 6, 6> cov_posts =
      RegistrationCovariance(scan_posts, map_posts, Eigen::Isometry3d::Identity(), 0.3,
                             Eigen::Vector3d(0, 0, 1.5), 1e-4, false);
  EXPECT_LT(std::sqrt(cov_posts(0, 0)), 0.2 * sx);
}

TEST(GnssFilter, ConstantBiasIsAbsorbedNotFollowed) {
  Drive d;
  const Eigen::Vector3d bias(0.3, -0.2, 0.0);
  // Float fixes off by a constant 0.36 m for 30 s; the odometry is perfect and says so.
  d.Run(
      30.0, kPerfectOdometry,
      [&](double, const Eigen::Vector3d& p) -> Eigen::Vector3d { return p + bias; },
      GnssStatus::kFloat, 0.3, Drift(0.001, 0.0));
  const Eigen::Vector3d p(30.0, 0.0, 0.0);
  EXPECT_LT((d.Output(p) - p).norm(), 0.02);
  EXPECT_EQ(d.rejected, 0);
  // What explains the fixes is the GNSS side: the bias and the T_W_G correction.
  const Eigen::Vector3d explained = d.filter.bias() + d.filter.x().segment<3>(0);
  EXPECT_LT((explained - bias).head<2>().norm(), 0.05);
}

TEST(GnssFilter, FalseFixIsRejectedAndHonestFixesAccepted) {
  Drive d;
  d.Run(60.0, kPerfectOdometry, kExact, GnssStatus::kFixed, 0.02, Drift(0.001, 0.0));
  EXPECT_EQ(d.rejected, 0);
  // A wrong integer fix: 0.3 m off, reported fixed with a 2 cm sigma, for 30 s.
  const int before = d.accepted;
  d.Run(
      30.0, kPerfectOdometry,
      [](double, const Eigen::Vector3d& p) -> Eigen::Vector3d {
        return p + Eigen::Vector3d(0.0, 0.3, 0.0);
      },
      GnssStatus::kFixed, 0.02, Drift(0.001, 0.0));
  EXPECT_EQ(d.accepted, before);
  EXPECT_GE(d.rejected, 299);
  const Eigen::Vector3d p(d.t, 0.0, 0.0);
  EXPECT_LT((d.Output(p) - p).norm(), 0.02);
  // Honest fixes again: accepted from the second on. The first is 0.3 m from the false fix
  // received 0.1 s before it, a jump its status calls impossible (the displacement test).
  const int rejected = d.rejected;
  d.Run(5.0, kPerfectOdometry, kExact, GnssStatus::kFixed, 0.02, Drift(0.001, 0.0));
  EXPECT_EQ(d.rejected, rejected + 1);
  const Eigen::Vector3d q(d.t, 0.0, 0.0);
  EXPECT_LT((d.Output(q) - q).norm(), 0.02);
}

TEST(GnssFilter, AFixedStreamThatJumpsFromFixToFixIsNotTaken) {
  // Fixes reported `fixed` (2 cm) that alternate 0.3 m in height from one to the next, from the
  // start, where the alignment's prior (1 m) lets the first in: a float's errors under a fixed
  // status. The second fails the innovation gate, and each after it is 0.3 m from the rejected
  // one before it, whatever its innovation: none but the first is taken.
  Drive d;
  d.Run(
      10.0, kPerfectOdometry,
      [](double t, const Eigen::Vector3d& p) -> Eigen::Vector3d {
        return p + Eigen::Vector3d(0.0, 0.0, std::lround(t * 10.0) % 2 == 0 ? 0.3 : 0.0);
      },
      GnssStatus::kFixed, 0.02, Drift(0.001, 0.0));
  EXPECT_EQ(d.accepted, 1);
  EXPECT_EQ(d.rejected, 99);
}

// Fixes that pass both gates after a rejected one are held: fused when their stream has passed
// for one displacement window, dropped if it fails first (a wrong fix's stream that wanders into
// the gates for a few fixes).
TEST(GnssFilter, FixesAfterARejectedOneAreFusedOnlyWhenTheirStreamPassesForAWindow) {
  Drive d;
  d.Run(20.0, kPerfectOdometry, kExact, GnssStatus::kFixed, 0.02, Drift(0.001, 0.0));
  ASSERT_EQ(d.rejected, 0);
  // By their height error: 1 m (the innovation gate), then 4 cm (the displacement test against
  // the 1 m one before it), then 4 cm fixes that pass both gates (held) for `passing` fixes,
  // then 1 m again.
  const auto burst = [&d](int passing) {
    const double t0 = d.t;
    return [t0, passing](double t, const Eigen::Vector3d& p) -> Eigen::Vector3d {
      const long k = std::lround((t - t0) * 10.0);
      const double dz = (k == 0 || k > passing + 1) ? 1.0 : 0.04;
      return p + Eigen::Vector3d(0.0, 0.0, dz);
    };
  };
  // Three passing fixes, 0.3 s, less than the 1 s window: held, then dropped when the stream fails.
  d.Run(0.6, kPerfectOdometry, burst(3), GnssStatus::kFixed, 0.02, Drift(0.001, 0.0));
  EXPECT_EQ(d.filter.held_dropped(), 3);
  EXPECT_EQ(d.filter.held_confirmed(), 0);
  EXPECT_EQ(d.rejected, 6);
  // Not fused: the status bias is untouched (fused, 4 cm fixes move it by centimetres).
  EXPECT_LT(std::abs(d.filter.bias().z()), 0.005);
  // Honest fixes again: the first after the 1 m one jumps from it (displacement test), the next
  // ten (one window) are held and the eleventh fuses them with it.
  const int accepted = d.accepted;
  d.Run(1.2, kPerfectOdometry, kExact, GnssStatus::kFixed, 0.02, Drift(0.001, 0.0));
  EXPECT_EQ(d.filter.held_confirmed(), 10);
  EXPECT_EQ(d.accepted, accepted + 11);
  EXPECT_EQ(d.filter.held_dropped(), 3);
  // A 4 cm stream that passes for longer than the window is taken whole, and moves the bias.
  d.Run(2.0, kPerfectOdometry, burst(19), GnssStatus::kFixed, 0.02, Drift(0.001, 0.0));
  EXPECT_EQ(d.filter.held_confirmed(), 20);
  EXPECT_GT(d.filter.bias().z(), 0.01);
}

// Each status's bias is a process of its own that runs through time: the receiver's error is a
// property of the place and the time, so a fixed solution a few seconds of float later has the
// error it had before them (decayed by its 5 s correlation). A fixed bias learned before a 2 s
// float stretch is still known after it: the first fixed fix does not pull the estimate towards
// its error again. (Reset at each status change, the bias starts at 0 and that fix's error is
// split between it and the state: the estimate jumps by a share of it.)
TEST(GnssFilter, AFixedBiasIsKeptAcrossAShortFloatStretch) {
  Drive d;
  const Eigen::Vector3d offset(0.0, 0.0, 0.06);
  const auto biased = [&](double, const Eigen::Vector3d& p) -> Eigen::Vector3d {
    return p + offset;
  };
  // Exact fixed fixes fix the alignment; then the fixed solution's error rises to 6 cm in height
  // for 5 s while the odometry claims 3 cm of drift per keyframe (the split between bias and
  // drift is the filter's).
  d.Run(20.0, kPerfectOdometry, kExact, GnssStatus::kFixed, 0.02, Drift(0.03, 0.0));
  d.Run(5.0, kPerfectOdometry, biased, GnssStatus::kFixed, 0.02, Drift(0.03, 0.0));
  const Eigen::Vector3d p(d.t, 0.0, 0.0);
  const double before = d.Output(p).z();
  const double bias = d.filter.bias().z();
  EXPECT_GT(bias, 0.01);
  d.Run(2.0, kPerfectOdometry, kExact, GnssStatus::kFloat, 0.3, Drift(0.03, 0.0));
  EXPECT_NE(d.filter.bias().z(), bias);  // the float's own
  d.Run(0.1, kPerfectOdometry, biased, GnssStatus::kFixed, 0.02, Drift(0.03, 0.0));
  EXPECT_EQ(d.rejected, 0);
  // The fixed bias, decayed over the 2.1 s (exp(-2.1 / 5) = 0.66), updated by one fix.
  EXPECT_GT(d.filter.bias().z(), 0.6 * bias);
  EXPECT_LT(std::abs(d.Output(p).z() - before), 0.1 * offset.z())
      << "before " << before << " after " << d.Output(p).z() << " bias " << bias;
}

// A held stream is also compared with its first fix: after a float stretch (the state uncertain
// by decimetres) a `fixed` stream whose error creeps by 3 cm per fix passes the displacement test
// fix to fix and the innovation gate for a dozen fixes, more than the 1 s window, but moves by
// 0.3 m/s against the status's centimetres: it is never fused.
TEST(GnssFilter, AHeldStreamThatCreepsFromItsFirstFixIsNeverFused) {
  Drive d;
  d.Run(20.0, kPerfectOdometry, kExact, GnssStatus::kFloat, 0.3, Drift(0.001, 0.0));
  const double t0 = d.t;
  const std::size_t first = d.decisions.size();
  // 5 m (the innovation gate), then 0 (the displacement test against it), then the creep.
  d.Run(
      2.0, kPerfectOdometry,
      [t0](double t, const Eigen::Vector3d& p) -> Eigen::Vector3d {
        const long k = std::lround((t - t0) * 10.0);
        return p + Eigen::Vector3d(0.0, 0.0, k == 0 ? 5.0 : 0.03 * static_cast<double>(k - 1));
      },
      GnssStatus::kFixed, 0.02, Drift(0.001, 0.0));
  const std::vector<GnssDecision> creep(d.decisions.begin() + static_cast<long>(first),
                                        d.decisions.end());
  ASSERT_EQ(creep.size(), 20u);  // 2 s: twice the window
  EXPECT_EQ(creep[2], GnssDecision::kHeld) << "the creep's first fix passes both gates";
  const auto held = std::count(creep.begin(), creep.end(), GnssDecision::kHeld);
  const auto displacement =
      std::count(creep.begin(), creep.end(), GnssDecision::kRejectedDisplacement);
  EXPECT_EQ(d.filter.held_confirmed(), 0);
  EXPECT_GE(held, 4);
  EXPECT_GE(displacement, 3);  // the hold test, not only the innovation gate, ends its holds
}

TEST(GnssFilter, AdaptiveInflationGrowsWithInconsistentFixesAndRelaxes) {
  Drive d;
  worlds::Rng rng(9);
  auto noisy = [&](double scale) {
    return [&rng, scale](double, const Eigen::Vector3d& p) -> Eigen::Vector3d {
      return p + Eigen::Vector3d(rng.Normal(0.0, scale), rng.Normal(0.0, scale), 0.0);
    };
  };
  // The white share of a 0.3 m fix (bias_fraction 0.9): consistent with the model.
  const double white = 0.3 * std::sqrt(0.1);
  d.Run(20.0, kPerfectOdometry, noisy(white), GnssStatus::kFloat, 0.3, Drift(0.001, 0.0));
  const double consistent = d.filter.inflation(GnssStatus::kFloat);
  EXPECT_LT(consistent, 2.0);
  // Four times the white noise the receiver's 0.3 m allows: the factor grows.
  d.Run(20.0, kPerfectOdometry, noisy(4.0 * white), GnssStatus::kFloat, 0.3, Drift(0.001, 0.0));
  const double inconsistent = d.filter.inflation(GnssStatus::kFloat);
  EXPECT_GT(inconsistent, 2.0 * consistent);
  d.Run(60.0, kPerfectOdometry, noisy(white), GnssStatus::kFloat, 0.3, Drift(0.001, 0.0));
  EXPECT_LT(d.filter.inflation(GnssStatus::kFloat), 0.5 * inconsistent);
}

TEST(GnssFilter, OdometryDriftIsCorrectedByExactGnss) {
  Drive d;
  d.Run(30.0, kPerfectOdometry, kExact, GnssStatus::kFixed, 0.02, Drift(0.001, 0.0));
  // From 30 m on each keyframe (every 5 m) adds 10 cm of sideways error, as its registration
  // covariance says: the odometry of a keyframe map drifts when a keyframe is placed. (An error
  // growing from the start would be a heading error of W itself: the T_W_G yaw absorbs it.)
  auto drifting = [](const Eigen::Vector3d& p) -> Eigen::Vector3d {
    const double steps = std::floor(std::max(0.0, p.x() - 30.0) / 5.0 + 1e-6);
    return p + Eigen::Vector3d(0.0, 0.1 * steps, 0.0);
  };
  d.Run(60.0, drifting, kExact, GnssStatus::kFixed, 0.02, Drift(0.1, 0.0));
  const Eigen::Vector3d p(d.t - 0.1, 0.0, 0.0);
  EXPECT_GT((drifting(p) - p).norm(), 1.0);
  EXPECT_LT((d.Output(drifting(p)) - p).norm(), 0.05);
}

// From 30 m on the odometry slips along the row by 1 cm per metre (5 cm per keyframe; a scan that
// repeats every tree pitch) but claims 1 mm per keyframe, with exact fixed fixes throughout.
const auto kSlipsFrom30m = [](const Eigen::Vector3d& p) -> Eigen::Vector3d {
  return p + Eigen::Vector3d(0.01 * std::max(0.0, p.x() - 30.0), 0.0, 0.0);
};
void SlipAlongTheRow(Drive* d) {
  d->Run(30.0, kPerfectOdometry, kExact, GnssStatus::kFixed, 0.02, Drift(0.001, 0.0));
  d->Run(60.0, kSlipsFrom30m, kExact, GnssStatus::kFixed, 0.02, Drift(0.001, 0.0));
}

// The slip of SlipAlongTheRow: with the adaptive drift noise the running
// mean innovation scales the horizontal drift up and exact GNSS pulls the output back; without it
// the output keeps the drift. (A jump past the innovation gate teaches nothing: it is a fault, and
// 60 s of rejections re-align.)
TEST(GnssFilter, AdaptiveDriftScaleFollowsAnOptimisticOdometry) {
  double error[2] = {0.0, 0.0};
  double scale[2] = {0.0, 0.0};
  for (int adaptive = 0; adaptive < 2; ++adaptive) {
    GnssFilterConfig c;
    c.drift_scale_max = adaptive ? 1e3 : 1.0;
    Drive d(c);
    SlipAlongTheRow(&d);
    const Eigen::Vector3d p(d.t - 0.1, 0.0, 0.0);
    error[adaptive] = (d.Output(kSlipsFrom30m(p)) - p).norm();
    scale[adaptive] = d.filter.drift_scale();
  }
  EXPECT_EQ(scale[0], 1.0);
  EXPECT_GT(error[0], 0.5);
  EXPECT_GT(scale[1], 10.0);
  // 0.57 -> 0.26 m: the random-walk drift lags the ramp, and the latency state (along the
  // motion too) keeps a part.
  EXPECT_LT(error[1], 0.5 * error[0]);
}

// The scaled drift is t_c's alone: a yaw drift about the sensor at q, 90 m out, adds to t_c
// the lever's covariance with psi_c, as at scale 1, and scale times the lever's variance, so
// a heading correction later turns the track about the sensor. (Scaled with the coupling, the
// covariance with psi_c grew by sqrt(scale) and a correction moved t_c by that much more than the
// turn about the sensor.)
TEST(GnssFilter, AScaledDriftKeepsTheTurnAboutTheSensor) {
  GnssFilterConfig c;
  c.drift_scale_max = 1e3;
  Drive d(c);
  SlipAlongTheRow(&d);
  const double scale = d.filter.drift_scales().x();
  ASSERT_GT(scale, 10.0);
  const Eigen::Vector3d at = kSlipsFrom30m(Eigen::Vector3d(d.t, 0.0, 0.0));
  // The sensor's position turned by the correction, about W's origin (R_c p).
  const double q = (d.filter.Correction() * at - d.filter.x().segment<3>(4)).x();
  const double sigma = 0.1 * kDegToRad;
  const Eigen::MatrixXd before = d.filter.P();
  d.filter.AddDrift(Drift(0.0, sigma), at);
  const Eigen::MatrixXd added = d.filter.P() - before;
  // -dpsi z x q: t_c's y moves by -q dpsi.
  EXPECT_NEAR(added(5, 7), -q * sigma * sigma, 0.01 * q * sigma * sigma);
  EXPECT_NEAR(added(5, 5), scale * q * q * sigma * sigma, 0.01 * scale * q * q * sigma * sigma);
}

// The first fix after a gap carries a large weight in the drift scales' running mean, and the
// gap's drift in its innovation covariance: the odometry steps 4 cm sideways during a 10 s gap
// in which its covariance grows by 3.2 cm (1-sigma), and the fixes return, exact. That is a
// 1.3-sigma innovation, not a drift the registration failed to report, so neither scale moves.
// (Judging the mean by the later fixes' far smaller innovation covariance took it for one and
// grew the horizontal scale.)
TEST(GnssFilter, AFixAfterAGapDoesNotRaiseTheDriftScale) {
  GnssFilterConfig c;
  c.drift_scale_max = 1e3;
  c.drift_scale_vertical_max = 1e3;
  Drive d(c);
  d.Run(30.0, kPerfectOdometry, kExact, GnssStatus::kFixed, 0.02, Drift(0.001, 0.0));
  const Eigen::Vector3d step(0.0, 0.04, 0.0);
  for (int k = 0; k < 10; ++k) {
    d.t += 1.0;
    d.filter.AddDrift(Drift(0.01, 0.0), Eigen::Vector3d(d.t, 0.0, 0.0) + step);
  }
  const auto stepped = [&step](const Eigen::Vector3d& p) -> Eigen::Vector3d { return p + step; };
  d.Run(30.0, stepped, kExact, GnssStatus::kFixed, 0.02, Drift(0.001, 0.0));
  EXPECT_EQ(d.rejected, 0);
  EXPECT_EQ(d.filter.drift_scales().x(), 1.0);
  EXPECT_EQ(d.filter.drift_scales().y(), 1.0);
}

// A levelling error of the odometry frame: after 10 m the map is pitched by 0.4 deg (a sparse
// 16-beam scan on bumpy ground: vlp16 and vineyard), so the track climbs 0.49 m over the next
// 70 m, while the registration claims 0.015 deg of tilt per keyframe. The fixes' heights show the
// climb; the vertical drift scale grows and the height's drift noise with it, and the output comes
// back to the level truth. The horizontal scale stays 1: nothing is wrong there. The levelling
// keeps the registration's own covariance (gnss_filter.h: a receiver's persistent vertical error
// would tilt the attitude too), so the scale does not turn it further than the fixes turn it
// without the scale.
TEST(GnssFilter, LevellingErrorOfTheOdometryIsCorrectedFromTheFixesHeights) {
  const double err = 0.4 * kDegToRad;
  const Eigen::Vector3d c(10.0, 0.0, 0.0);
  auto pitched = [err, c](const Eigen::Vector3d& p) -> Eigen::Vector3d {
    if (p.x() <= c.x()) return p;
    return c + Eigen::AngleAxisd(-err, Eigen::Vector3d::UnitY()) * (p - c);
  };
  const DriftCov claimed = Drift(0.001, 0.001 * kDegToRad, 0.015 * kDegToRad);
  double error[2] = {0.0, 0.0};
  double level[2] = {0.0, 0.0};
  for (int adaptive = 0; adaptive < 2; ++adaptive) {
    GnssFilterConfig config;
    config.drift_scale_max = adaptive ? 1e3 : 1.0;
    config.drift_scale_vertical_max = config.drift_scale_max;
    Drive d(config);
    d.Run(80.0, pitched, kExact, GnssStatus::kFixed, 0.02, claimed);
    const Eigen::Vector3d p(d.t - 0.1, 0.0, 0.0);
    ASSERT_GT((pitched(p) - p).norm(), 0.45);
    error[adaptive] = (d.Output(pitched(p)) - p).norm();
    level[adaptive] = d.filter.level_rad().y();
    if (adaptive == 1) {
      EXPECT_GT(d.filter.drift_scales().y(), 10.0);
      EXPECT_EQ(d.filter.drift_scales().x(), 1.0);
    }
  }
  // Without the scale the levelling drifts only by the claimed 0.015 deg per keyframe and the
  // output keeps a third of the climb (0.17 of 0.49 m). With it the height's random walk follows
  // the fixes, lagging the climb's ramp (0.15 m). (With the levelling scaled as well it was
  // 0.08 m: a pitched map is a ramp, which a tilt state follows; but so is the climb of a
  // receiver's NLOS error, and the tilt would turn every published attitude with it.)
  EXPECT_GT(error[0], 0.12);
  EXPECT_LT(error[1], 0.9 * error[0]);
  // Both take part of the pitch from the fixes; the scale adds none of it.
  EXPECT_GT(level[0], 0.1 * err);
  EXPECT_LE(std::abs(level[1]), std::abs(level[0]) + 0.05 * err);
}

TEST(GnssFilter, YawErrorOfTheOdometryIsRecoveredOnAStraightDrive) {
  Drive d;
  d.Run(30.0, kPerfectOdometry, kExact, GnssStatus::kFixed, 0.02, Drift(0.001, 0.01 * kDegToRad));
  // At 30 m a registration with a weakly observed yaw (its covariance says 2 degrees) turns the
  // odometry's heading by 2 degrees (about the point at 30 m).
  const double err = 2.0 * kDegToRad;
  const Eigen::Vector3d c(30.0, 0.0, 0.0);
  d.filter.AddDrift(Drift(0.001, err), c);
  auto yawed = [err, c](const Eigen::Vector3d& p) -> Eigen::Vector3d {
    return c + Eigen::AngleAxisd(err, Eigen::Vector3d::UnitZ()) * (p - c);
  };
  d.Run(30.0, yawed, kExact, GnssStatus::kFixed, 0.02, Drift(0.001, 0.01 * kDegToRad));
  // The output frame turns the heading back: psi_c = -2 deg, the position on the truth.
  EXPECT_NEAR(d.filter.x()(7), -err, 0.1 * kDegToRad);
  const Eigen::Vector3d p(d.t - 0.1, 0.0, 0.0);
  EXPECT_GT((yawed(p) - p).norm(), 0.9);
  EXPECT_LT((d.Output(yawed(p)) - p).norm(), 0.03);
}

// A LiDAR-body yaw calibration error (the field preset's 0.5 deg mount yaw) turns the odometry's
// whole track from the start and leaves its heading (yaw rotations commute: D^-1 T D). T_W_G,
// fitted to that track, turns the fixes with it: in the filter's initial frame they lie on the
// turned track too. Driving straight along x, `course` says whether the straight windows of the
// track (non-holonomic constraint) reach the filter; returns the output position error at the end.
struct MountYawDrive {
  double err_rad;
  GnssFilter filter;
  CourseWindow window;
  int course_updates = 0;

  MountYawDrive(double err, double prior_rad) : err_rad(err), filter(Config(prior_rad)) {
    filter.Initialize(0.0);
  }
  static GnssFilterConfig Config(double prior_rad) {
    GnssFilterConfig c;
    c.odometry_yaw_sigma_rad = prior_rad;
    return c;
  }
  Eigen::Vector3d Turned(const Eigen::Vector3d& p) const {
    return Eigen::AngleAxisd(err_rad, Eigen::Vector3d::UnitZ()) * p;
  }
  // The published pose error at the end (position, heading in rad).
  std::pair<double, double> Run(double duration_s, bool course) {
    const Eigen::Vector3d lever(0.154, 0.02, -0.623);  // Table 1's antenna
    double t = 0.0;
    for (; t < duration_s - 1e-9; t += 0.1) {
      const Eigen::Vector3d body(t, 0.0, 0.0);  // truth; heading 0 in truth and odometry
      const Eigen::Vector3d p_odom = Turned(body) + lever;
      const Eigen::Vector3d z = Turned(body + lever);
      filter.Update(t, z, p_odom, Turned(Eigen::Vector3d(1.0, 0.0, 0.0)), GnssStatus::kFixed, 0.02,
                    kRegCov, lever);
      if (std::fmod(t + 1e-6, 5.0) < 0.1) filter.AddDrift(Drift(0.001, 0.001 * kDegToRad), p_odom);
      CourseSample sample;
      if (course &&
          window.Add(filter.config(), Turned(body), Eigen::Matrix3d::Identity(), &sample)) {
        course_updates += filter.UpdateCourse(sample) ? 1 : 0;
      }
    }
    Eigen::Isometry3d T_odom = Eigen::Isometry3d::Identity();
    T_odom.translation() = Turned(Eigen::Vector3d(t - 0.1, 0.0, 0.0));
    const Eigen::Isometry3d out = filter.Output(T_odom);
    const double heading = std::atan2(out.linear()(1, 0), out.linear()(0, 0));
    return {(out.translation() - Eigen::Vector3d(t - 0.1, 0.0, 0.0)).norm(), heading};
  }
};

TEST(GnssFilter, TrackYawOfAMountErrorIsRecoveredOnAStraightDrive) {
  const double err = 0.5 * kDegToRad;
  MountYawDrive d(err, 1.0 * kDegToRad);
  const auto [position_error, heading] = d.Run(80.0, true);
  EXPECT_GE(d.course_updates, 14);
  // psi_e turns the track back; the fixes' frame was turned by the fit: psi_g takes that.
  EXPECT_NEAR(d.filter.track_yaw_rad(), -err, 0.05 * kDegToRad);
  EXPECT_NEAR(d.filter.x()(3), err, 0.05 * kDegToRad);
  EXPECT_LT(position_error, 0.05);
  // The heading was right and stays right.
  EXPECT_LT(std::abs(heading), 0.05 * kDegToRad);
  // Without the straight windows the fixes cannot tell the track's yaw from T_W_G's: the output
  // stays on the turned track (0.7 m off at 80 m).
  MountYawDrive without(err, 1.0 * kDegToRad);
  EXPECT_GT(without.Run(80.0, false).first, 0.5);
  // With a zero prior psi_e stays 0 whatever the windows say.
  MountYawDrive off(err, 0.0);
  off.Run(80.0, true);
  EXPECT_EQ(off.filter.track_yaw_rad(), 0.0);
}

// T_W_G's yaw psi_g (report.json: faults.gnss_frame_yaw_sigma_deg) is the start heading in ENU,
// which the anchored ATE takes from the truth. The fixes see psi_g + psi_e, the track's yaw (a
// consider state), and the lever arm (0.15 m) hardly tells them apart: however many there are,
// psi_g stays as uncertain as psi_e's prior (1 deg here). The straight windows see psi_e, and
// with them psi_g's sigma falls far below it (field, seed 1: 0.42 deg at the first alignment,
// 0.083 deg at the end, as the README gives it).
TEST(GnssFilter, TheFramesYawIsLearntWithTheStraightWindowsNotFromTheFixesAlone) {
  const double err = 0.5 * kDegToRad;
  const double prior = 1.0 * kDegToRad;
  MountYawDrive with(err, prior);
  MountYawDrive without(err, prior);
  with.Run(80.0, true);
  without.Run(80.0, false);
  EXPECT_GT(without.filter.frame_yaw_sigma_rad(), 0.9 * prior);
  EXPECT_LT(with.filter.frame_yaw_sigma_rad(), 0.2 * prior);
}

TEST(GnssFilter, AHeadingErrorIsCorrectedAsHeadingNotAsTrackYaw) {
  // The odometry's heading and track turn together by 2 deg at 30 m (a weakly observed
  // registration yaw): the straight windows see no crab, so psi_e stays 0 and psi_c takes it.
  GnssFilterConfig c;
  c.odometry_yaw_sigma_rad = 1.0 * kDegToRad;
  Drive d(c);
  d.Run(30.0, kPerfectOdometry, kExact, GnssStatus::kFixed, 0.02, Drift(0.001, 0.01 * kDegToRad));
  const double err = 2.0 * kDegToRad;
  const Eigen::Vector3d c0(30.0, 0.0, 0.0);
  d.filter.AddDrift(Drift(0.001, err), c0);
  CourseWindow window;
  for (; d.t < 60.0 - 1e-9; d.t += 0.1) {
    const Eigen::Vector3d truth(d.t, 0.0, 0.0);
    const Eigen::Vector3d odom =
        c0 + Eigen::AngleAxisd(err, Eigen::Vector3d::UnitZ()) * (truth - c0);
    d.filter.Update(d.t, truth, odom, Eigen::Vector3d(1.0, 0.0, 0.0), GnssStatus::kFixed, 0.02,
                    kRegCov);
    CourseSample sample;
    const Eigen::Matrix3d attitude = Eigen::AngleAxisd(err, Eigen::Vector3d::UnitZ()).matrix();
    if (window.Add(d.filter.config(), odom, attitude, &sample)) d.filter.UpdateCourse(sample);
  }
  EXPECT_GT(d.filter.course_updates(), 4);
  // psi_c takes at least 90 % of it. The fixes see the sum psi_g + psi_c + psi_e and the
  // windows psi_e = 0; what splits the sum between psi_c and psi_g is their priors and the
  // drift (94 % to psi_c here: the fixes leave psi_e, a consider state, to the windows).
  EXPECT_NEAR(d.filter.x()(7), -err, 0.1 * err);
  EXPECT_LT(std::abs(d.filter.track_yaw_rad()), 0.05 * kDegToRad);
}

// The gyro heading reference of an MTi-630 class gyro (config.h's imu.gyro_* defaults).
GnssFilterConfig GyroConfig() {
  GnssFilterConfig c;
  c.gyro_heading = true;
  c.gyro_noise_density_radps_rthz = 0.007 * kDegToRad;
  c.gyro_bias_sigma_radps = 0.0046 * kDegToRad;
  c.gyro_bias_walk_radps2_rthz = 8.0 / 3600.0 * kDegToRad * std::sqrt(0.03);
  c.gyro_scale_sigma = 1e-3;
  return c;
}

// A straight drive along x at 1 m/s from the filter's start, fixes every 0.1 s, a keyframe every
// 5 m whose registration claims 0.02 deg of yaw drift. At 10 m the odometry's heading and track
// turn by 0.2 deg about that point (a registration that missed a real turn: vineyard, seed 5),
// ten times what it claimed. `gyro`: the exact gyro heading is compared at each keyframe.
// Returns psi_c at 60 m.
double OptimisticHeadingDrift(bool gyro, GnssFilter* f) {
  const double err = 0.2 * kDegToRad;
  const Eigen::Vector3d c0(10.0, 0.0, 0.0);
  f->Initialize(0.0);
  f->StartGyro(5.0, 0.0, 0.0, Eigen::Vector3d::Zero());
  for (double t = 0.0; t < 60.0 - 1e-9; t += 0.1) {
    const Eigen::Vector3d truth(t, 0.0, 0.0);
    const bool turned = t > 10.0 - 1e-9;
    const Eigen::Vector3d odom =
        turned ? c0 + Eigen::AngleAxisd(err, Eigen::Vector3d::UnitZ()) * (truth - c0) : truth;
    f->Update(t, truth, odom, Eigen::Vector3d(1.0, 0.0, 0.0), GnssStatus::kFixed, 0.02, kRegCov);
    f->PropagateGyro(0.1, 0.0);
    if (std::fmod(t + 1e-6, 5.0) < 0.1) {
      const DriftCov drift = Drift(0.001, 0.02 * kDegToRad);
      f->AddDrift(drift, odom);
      // The gyro's heading is the truth's (0), the odometry's is err once turned.
      if (gyro) f->UpdateHeading(0.0 - (turned ? err : 0.0), drift(5, 5));
    }
  }
  return f->x()(7);
}

TEST(GnssFilter, GyroHeadingTakesAHeadingDriftTheFixesCannotTellFromTheAlignment) {
  // The fixes see the track turned by psi_g + psi_c alike. Without the gyro the claimed 0.02 deg
  // holds psi_c and T_W_G's yaw takes the turn.
  GnssFilter without(GyroConfig());
  const double psi_c_fixes = OptimisticHeadingDrift(false, &without);
  EXPECT_LT(std::abs(psi_c_fixes), 0.04 * kDegToRad);
  EXPECT_GT(std::abs(without.x()(3)), 0.14 * kDegToRad);
  // With it, the change of the gyro's heading against the odometry's says the heading turned:
  // held out at 10 m, confirmed at 15 m, psi_c takes it and T_W_G's yaw error halves. (Not all
  // of it: over the next 45 s the fixes pull part of it into the gyro's own error, which its
  // 0.0046 deg/s bias prior allows at about 1 sigma.)
  GnssFilter with(GyroConfig());
  const double psi_c = OptimisticHeadingDrift(true, &with);
  EXPECT_EQ(with.heading_rejected(), 1);
  EXPECT_EQ(with.heading_drifts(), 1);
  EXPECT_LT(psi_c, -0.06 * kDegToRad);
  EXPECT_LT(std::abs(with.x()(3)), 0.1 * kDegToRad);
}

TEST(GnssFilter, GyroHeadingHoldsOutAChangeUntilTheNextConfirmsIt) {
  GnssFilter f(GyroConfig());
  f.Initialize(0.0);
  f.StartGyro(5.0, 0.0, 1e-8, Eigen::Vector3d::Zero());
  const double r = std::pow(0.02 * kDegToRad, 2);
  // One heading 1 deg off (a mis-stamped sweep in a turn), then a consistent one: both leave
  // psi_c where it was.
  EXPECT_FALSE(f.UpdateHeading(1.0 * kDegToRad, r));
  EXPECT_EQ(f.x()(7), 0.0);
  EXPECT_TRUE(f.UpdateHeading(0.0, r));
  EXPECT_NEAR(f.x()(7), 0.0, 1e-9);
  // One off, then one off the other way: held out both times.
  EXPECT_FALSE(f.UpdateHeading(1.0 * kDegToRad, r));
  EXPECT_FALSE(f.UpdateHeading(-1.0 * kDegToRad, r));
  // The next agrees with the last: the heading drifted. psi_c's drift grows by the excess and
  // the update follows the gyro.
  EXPECT_TRUE(f.UpdateHeading(-1.0 * kDegToRad, r));
  EXPECT_EQ(f.heading_drifts(), 1);
  EXPECT_EQ(f.heading_rejected(), 3);
  EXPECT_NEAR(f.x()(7), -1.0 * kDegToRad, 0.1 * kDegToRad);
}

TEST(GnssFilter, AGyroRestartCarriesNoHeading) {
  GnssFilter f(GyroConfig());
  f.Initialize(0.0);
  f.StartGyro(5.0, 0.0, std::pow(0.5 * kDegToRad, 2), Eigen::Vector3d::Zero());
  const double var_before = f.P()(7, 7);
  // After a gap the reference is the published heading: comparing it right away says nothing
  // of psi_c, whatever the gyro's own noise.
  const double offset = f.RestartGyro();
  EXPECT_EQ(offset, f.x()(7));
  EXPECT_TRUE(f.UpdateHeading(offset, std::pow(0.01 * kDegToRad, 2)));
  EXPECT_NEAR(f.P()(7, 7), var_before, 1e-6 * var_before);
  // Before the restart the same comparison pins psi_c to the gyro's few hundredths of a degree.
  GnssFilter g(GyroConfig());
  g.Initialize(0.0);
  g.StartGyro(5.0, 0.0, std::pow(0.5 * kDegToRad, 2), Eigen::Vector3d::Zero());
  EXPECT_TRUE(g.UpdateHeading(0.0, std::pow(0.01 * kDegToRad, 2)));
  EXPECT_LT(std::sqrt(g.P()(7, 7)), 0.05 * kDegToRad);
}

// A straight level drive along x with a keyframe every 5 m and the straight windows fed to the
// filter; `odom` maps the true body position to the odometry's, `gnss` to the fix.
template <class Odom, class Gnss>
void LevelDriveWithWindows(double duration_s, Odom odom, Gnss gnss, GnssFilter* f) {
  CourseWindow window;
  for (double t = 0.0; t < duration_s - 1e-9; t += 0.1) {
    const Eigen::Vector3d truth(t, 0.0, 0.0);
    f->Update(t, gnss(truth), odom(truth), Eigen::Vector3d(1.0, 0.0, 0.0), GnssStatus::kFixed, 0.02,
              kRegCov);
    if (std::fmod(t + 1e-6, 5.0) < 0.1) f->AddDrift(Drift(0.001, 0.001 * kDegToRad), odom(truth));
    CourseSample sample;
    if (window.Add(f->config(), odom(truth), Eigen::Matrix3d::Identity(), &sample)) {
      f->UpdateCourse(sample);
    }
  }
}

TEST(GnssFilter, TrackPitchIsTakenFromTheClimbNotFromTheFixesHeight) {
  GnssFilterConfig c;
  c.odometry_yaw_sigma_rad = 1.0 * kDegToRad;
  // A mount pitch error tilts the odometry's track about its start: driving level along x it
  // sinks 5 mm per metre (0.3 deg) while the body's pitch stays level.
  const double err = 0.3 * kDegToRad;
  auto tilted = [err](const Eigen::Vector3d& p) -> Eigen::Vector3d {
    return Eigen::AngleAxisd(err, Eigen::Vector3d::UnitY()) * p;
  };
  auto exact = [](const Eigen::Vector3d& p) -> Eigen::Vector3d { return p; };
  GnssFilter f(c);
  f.Initialize(0.0);
  LevelDriveWithWindows(60.0, tilted, exact, &f);
  EXPECT_NEAR(f.track_tilt_rad().y(), -err, 0.05 * kDegToRad);
  Eigen::Isometry3d T_odom = Eigen::Isometry3d::Identity();
  T_odom.translation() = tilted(Eigen::Vector3d(59.9, 0.0, 0.0));
  EXPECT_GT(std::abs(T_odom.translation().z()), 0.25);
  EXPECT_LT((f.Output(T_odom).translation() - Eigen::Vector3d(59.9, 0.0, 0.0)).norm(), 0.03);

  // A level odometry and fixes whose height drifts by 5 mm per metre (a slow vertical error
  // under canopy): the track is not tilted by it.
  GnssFilter g(c);
  g.Initialize(0.0);
  auto sinking = [](const Eigen::Vector3d& p) -> Eigen::Vector3d {
    return p - Eigen::Vector3d(0.0, 0.0, 0.005 * p.x());
  };
  LevelDriveWithWindows(60.0, exact, sinking, &g);
  EXPECT_LT(g.track_tilt_rad().norm(), 0.02 * kDegToRad);
}

TEST(CourseWindow, StraightWindowsGiveTheirCrabAndClimbAndTurningOnesNone) {
  GnssFilterConfig c;
  for (const double crab_deg : {-0.7, 0.0, 0.3, 2.0}) {
    CourseWindow w;
    const double crab = crab_deg * kDegToRad;
    const double climb = -0.5 * crab;  // the track sinking or climbing against a level body
    const double heading = 0.4;        // driving north-east, the track crabbing by `crab`
    const Eigen::Matrix3d attitude = Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).matrix();
    int windows = 0;
    for (int k = 0; k <= 120; ++k) {
      const double s = 0.1 * k;
      const Eigen::Vector3d p(s * std::cos(heading + crab), s * std::sin(heading + crab),
                              s * std::tan(climb));
      CourseSample out;
      if (w.Add(c, p, attitude, &out)) {
        ++windows;
        EXPECT_NEAR(out.crab_rad, crab, 1e-9) << "crab " << crab_deg;
        // A level body: the sigmas are the floor.
        EXPECT_DOUBLE_EQ(out.crab_sigma_rad, c.course_sigma_rad);
        EXPECT_DOUBLE_EQ(out.climb_sigma_rad, c.course_sigma_rad);
        EXPECT_NEAR(out.climb_rad, climb, 1e-9) << "crab " << crab_deg;
        EXPECT_NEAR(out.heading_rad, heading, 1e-9);
      }
    }
    EXPECT_EQ(windows, 2) << "crab " << crab_deg;  // 12 m: two 5 m windows
  }
  // A row-end turn of 90 deg over 12 m: no window stays within 1 deg long enough.
  CourseWindow w;
  int windows = 0;
  for (int k = 0; k <= 120; ++k) {
    const double a = 0.5 * glio::units::kPi * k / 120.0;
    const double r = 12.0 / (0.5 * glio::units::kPi);
    CourseSample out;
    windows += w.Add(c, Eigen::Vector3d(r * std::sin(a), r * (1.0 - std::cos(a)), 0.0),
                     Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).matrix(), &out)
                   ? 1
                   : 0;
  }
  EXPECT_EQ(windows, 0);
}

// A straight drive along x over bumps: the bumpy scenario's ground (0.15 m every 4 m) under a
// chassis of 0.6 m wheelbase, whose pitch follows the ground over it, rolling by 5 deg over
// bumps 3.3 m apart under one track, the body origin 0.5 m above the ground. No mount error:
// the windows' crab and climb are only the lever's sway. Returns the filter's track rotation
// (yaw, roll, pitch; rad) after 60 m of windows.
Eigen::Vector3d TrackRotationOverBumps(double lever_m) {
  GnssFilterConfig c;
  c.odometry_yaw_sigma_rad = 1.0 * kDegToRad;
  c.course_lever_m = lever_m;
  GnssFilter f(c);
  f.Initialize(0.0);
  const double pi = glio::units::kPi;
  const auto ground = [pi](double s) { return 0.15 * std::sin(2.0 * pi * s / 4.0); };
  CourseWindow window;
  for (int k = 0; k <= 600; ++k) {
    const double s = 0.1 * k;
    const double wheelbase = 0.6;
    const double rear = ground(s - 0.5 * wheelbase);
    const double front = ground(s + 0.5 * wheelbase);
    const double elevation = std::atan2(front - rear, wheelbase);
    const double roll = 5.0 * kDegToRad * std::sin(2.0 * pi * s / 3.3 + 1.0);
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(-elevation, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    const Eigen::Vector3d body =
        Eigen::Vector3d(s, 0.0, 0.5 * (front + rear)) + R * Eigen::Vector3d(0.0, 0.0, 0.5);
    CourseSample sample;
    if (window.Add(c, body, R, &sample)) {
      if (lever_m > 0.0) {
        EXPECT_GT(sample.climb_sigma_rad, c.course_sigma_rad);
      }
      f.UpdateCourse(sample);
    }
  }
  return {f.track_yaw_rad(), f.track_tilt_rad().x(), f.track_tilt_rad().y()};
}

TEST(GnssFilter, BodySwayOnRoughGroundDoesNotTurnOrTiltTheTrack) {
  // The windows' sigmas grow with the roll and pitch spread: the track stays as it is.
  EXPECT_LT(TrackRotationOverBumps(1.0).cwiseAbs().maxCoeff(), 0.05 * kDegToRad);
  // Without the sway term (the fixed 0.2 deg floor alone) the same windows turn it.
  EXPECT_GT(TrackRotationOverBumps(0.0).cwiseAbs().maxCoeff(), 0.2 * kDegToRad);
}

TEST(GnssFilter, CourseGateDropsASideslipWindow) {
  GnssFilterConfig c;
  c.odometry_yaw_sigma_rad = 1.0 * kDegToRad;
  GnssFilter f(c);
  f.Initialize(0.0);
  CourseSample level;  // a straight, level window without crab
  level.crab_sigma_rad = level.climb_sigma_rad = c.course_sigma_rad;
  for (int k = 0; k < 20; ++k) EXPECT_TRUE(f.UpdateCourse(level));
  // After 20 windows of no crab psi_e is known to 0.05 deg: a 3 deg crab is a sideslip.
  CourseSample slip = level;
  slip.crab_rad = 3.0 * kDegToRad;
  EXPECT_FALSE(f.UpdateCourse(slip));
  EXPECT_EQ(f.course_rejected(), 1);
  EXPECT_LT(std::abs(f.track_yaw_rad()), 1e-9);
}

TEST(GnssFilter, LatencyIsEstimatedFromSpeedChanges) {
  GnssFilterConfig c;
  Drive d(c);
  const double latency = 0.15;
  // Speed alternating between 0.5 and 2 m/s every 5 s: the fix lags by v * latency.
  double x = 0.0;
  for (double t = 0.0; t < 120.0; t += 0.1) {
    const double v = std::fmod(t, 10.0) < 5.0 ? 0.5 : 2.0;
    x += v * 0.1;
    const Eigen::Vector3d p(x, 0.0, 0.0);
    d.filter.Update(t, p - Eigen::Vector3d(v * latency, 0.0, 0.0), p, Eigen::Vector3d(v, 0, 0),
                    GnssStatus::kFixed, 0.02, kRegCov);
  }
  EXPECT_NEAR(d.filter.latency_s(), latency, 0.03);
  EXPECT_GT(d.filter.latency_updates(), 10);
}

// At a cruise the latency's trail -v L lies along the motion, where the odometry drifts too,
// and its changes are a speed ripple's few cm/s, under what the odometry's own errors put into
// them on rough ground (field, seed 1: learning from every window with a prior of 0.026 s, L
// fell from the alignment's 0.077 s to 0.050 s over the first row, the receiver's latency
// 0.11 s). So neither the fixes' positions nor a window whose velocity changed by less than
// latency_min_dv_mps move it: here a prior 0.06 s off stays where it is over a 100 s cruise with
// a +-0.05 m/s ripple, and the first start from rest moves it. (Fused with the positions, the
// ripple's -dv dL took it from 0.05 to 0.100 s over the cruise.)
TEST(GnssFilter, ACruiseDoesNotMoveTheLatencyAStartDoes) {
  const double latency = 0.11;
  GnssFilterConfig c;
  c.latency_mean_s = 0.05;
  c.latency_sigma_s = 0.05;
  Drive d(c);
  double x = 0.0;
  const auto step = [&](double v) {
    x += v * 0.1;
    const Eigen::Vector3d p(x, 0.0, 0.0);
    d.filter.Update(d.t, p - Eigen::Vector3d(v * latency, 0.0, 0.0), p, Eigen::Vector3d(v, 0, 0),
                    GnssStatus::kFixed, 0.02, kRegCov);
    if (std::fmod(d.t + 1e-6, 5.0) < 0.1) d.filter.AddDrift(Drift(0.001, 0.0), p);
    d.t += 0.1;
  };
  for (int k = 0; k < 1000; ++k) step(1.0 + 0.05 * std::sin(2.0 * glio::units::kPi * d.t / 4.0));
  EXPECT_NEAR(d.filter.latency_s(), c.latency_mean_s, 1e-9);
  EXPECT_EQ(d.filter.latency_updates(), 0);
  // A stop and a start from rest at 0.5 m/s^2.
  for (int k = 0; k < 50; ++k) step(0.0);
  for (int k = 0; k < 100; ++k) step(std::min(1.0, 0.05 * (k + 1)));
  EXPECT_GT(d.filter.latency_updates(), 0);
  EXPECT_NEAR(d.filter.latency_s(), latency, 0.02);
}

// The accelerometer levelling reference of an MTi-630 class accelerometer (config.h's
// imu.accel_* defaults: a 2 mg horizontal bias prior), its adaptive scale on.
GnssFilterConfig LevelConfig() {
  GnssFilterConfig c;
  c.gravity_level = true;
  c.accel_bias_sigma_mps2 = 2e-3 * c.gravity_mps2;
  c.level_scale_max = 1000.0;
  return c;
}

// A window's reading of a needed levelling correction `level` (about W's x, y) and a horizontal
// accelerometer bias b at heading h: z = (-e_y, e_x) + R_xy b / g (fusion/gravity_level.h).
LevelSample Window(const Eigen::Vector2d& level, const Eigen::Vector2d& b, double h, double g) {
  LevelSample s;
  s.R_mean = Eigen::AngleAxisd(h, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  s.z = Eigen::Vector2d(-level.y(), level.x()) + s.R_mean.topLeftCorner<2, 2>() * b / g;
  s.r = std::pow(0.01 * kDegToRad, 2);
  s.duration_s = 5.0;
  return s;
}

// A drive along x whose registrations claim 0.01 deg of roll and pitch per keyframe (one every
// 5 s, to 40 s), a levelling window at each; at 10 s the odometry frame rolls by `roll`.
void RollAtTenSeconds(double roll, GnssFilter* f) {
  f->Initialize(0.0);
  f->StartLevel(Eigen::Matrix3d::Identity(), Eigen::Vector2d::Zero());
  for (double t = 5.0; t <= 40.0 + 1e-9; t += 5.0) {
    f->AddDrift(Drift(0.001, 0.0, 0.01 * kDegToRad), Eigen::Vector3d(t, 0.0, 0.0));
    const Eigen::Vector2d level(t > 10.0 ? roll : 0.0, 0.0);
    f->UpdateLevel(Window(level, Eigen::Vector2d::Zero(), 0.0, f->config().gravity_mps2),
                   Eigen::Vector3d(t, 0, 0));
  }
}

TEST(GnssFilter, GravityLevelFollowsATiltTheRegistrationsDidNotClaim) {
  // The registrations claim 0.01 deg of roll and pitch per keyframe; at 10 s the odometry frame
  // rolls by 0.3 deg (a 16-beam scan in narrow rows: vineyard, seed 7). Its first window is
  // held out, the next confirms it, and the levelling takes the roll; the scale learns that the
  // registrations' covariance is optimistic.
  const double roll = 0.3 * kDegToRad;
  GnssFilter f(LevelConfig());
  RollAtTenSeconds(roll, &f);
  const Eigen::Vector2d none = Eigen::Vector2d::Zero();
  EXPECT_EQ(f.level_rejected(), 1);
  EXPECT_EQ(f.level_drifts(), 1);
  EXPECT_NEAR(f.level_rad().x(), roll, 0.05 * roll);
  EXPECT_LT(std::abs(f.level_rad().y()), 0.01 * roll);
  EXPECT_GT(f.level_scale(), 10.0);
  // Without the reference the fixes alone would have to see it: the levelling stays at 0.
  GnssFilterConfig off = LevelConfig();
  off.gravity_level = false;
  GnssFilter g(off);
  g.Initialize(0.0);
  g.StartLevel(Eigen::Matrix3d::Identity(), Eigen::Vector2d::Zero());
  EXPECT_FALSE(
      g.UpdateLevel(Window(Eigen::Vector2d(roll, 0.0), none, 0.0, 9.8), Eigen::Vector3d::Zero()));
  EXPECT_EQ(g.level_rad().x(), 0.0);
}

// The levelling's scale says the registrations under-claim their tilt; the tilt they did not
// claim is about the sensor where it happened, like the one they did, so a window that corrects
// it turns the track about that place: the published position there stays where it was. (Scaled
// on the levelling's variance alone, the correction turned the track about the odometry origin,
// 45 m away, and moved that position by most of the lever.)
TEST(GnssFilter, GravityLevelTurnsTheTrackAboutWhereItTilted) {
  const double roll = 0.3 * kDegToRad;
  GnssFilter f(LevelConfig());
  // As above: a roll at 10 s the registrations did not claim teaches the scale.
  RollAtTenSeconds(roll, &f);
  const Eigen::Vector2d none = Eigen::Vector2d::Zero();
  ASSERT_GT(f.level_scale(), 10.0);
  // At 45 m the odometry frame pitches by 0.05 deg about the sensor; the windows after it see it.
  const Eigen::Vector3d tilted_at(45.0, 0.0, 0.0);
  f.AddDrift(Drift(0.001, 0.0, 0.01 * kDegToRad), tilted_at);
  const Eigen::Vector3d before = f.Correction() * tilted_at;
  const double pitch = 0.05 * kDegToRad;
  for (double t = 50.0; t <= 60.0 + 1e-9; t += 5.0) {
    f.UpdateLevel(Window(Eigen::Vector2d(roll, pitch), none, 0.0, f.config().gravity_mps2),
                  Eigen::Vector3d(t, 0, 0));
  }
  EXPECT_NEAR(f.level_rad().y(), pitch, 0.3 * pitch);
  // The lever from the origin: 0.05 deg over 45 m is 3.9 cm.
  EXPECT_LT((f.Correction() * tilted_at - before).norm(), 0.2 * pitch * tilted_at.x())
      << "moved by " << (f.Correction() * tilted_at - before).transpose();
}

TEST(GnssFilter, GravityLevelTellsTheAccelerometerBiasFromTheLevellingOverATurn) {
  // The static calibration at heading 0 took a 1.8 mg horizontal bias for tilt: W is off level
  // by -M^-1 b / g, and at heading 0 the windows read 0. After a U-turn the bias turns with the
  // body and the levelling does not: the windows read -2 b / g, and the filter splits it.
  const double g = LevelConfig().gravity_mps2;
  const Eigen::Vector2d b(0.015, -0.01);
  const Eigen::Vector2d level(-b.y() / g, b.x() / g);  // -M^T b / g
  GnssFilter f(LevelConfig());
  f.Initialize(0.0);
  f.StartLevel(Eigen::Matrix3d::Identity(), Eigen::Vector2d::Zero());
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(Window(level, b, 0.0, g).z.norm(), 0.0, 1e-15);
    EXPECT_TRUE(f.UpdateLevel(Window(level, b, 0.0, g), Eigen::Vector3d::Zero()));
  }
  EXPECT_LT(f.accel_bias_mps2().norm(), 1e-12);  // nothing to tell them apart yet
  for (int k = 0; k < 4; ++k) {
    EXPECT_TRUE(f.UpdateLevel(Window(level, b, glio::units::kPi, g), Eigen::Vector3d::Zero()));
  }
  EXPECT_EQ(f.level_rejected(), 0);
  EXPECT_NEAR(f.accel_bias_mps2().x(), b.x(), 0.05 * b.norm());
  EXPECT_NEAR(f.accel_bias_mps2().y(), b.y(), 0.05 * b.norm());
  EXPECT_NEAR(f.level_rad().x(), level.x(), 0.05 * level.norm());
  EXPECT_NEAR(f.level_rad().y(), level.y(), 0.05 * level.norm());
}

TEST(GnssFilter, GravityLevelDropsAWindowTheNextDoesNotConfirm) {
  // One window 0.5 deg off (a disturbance no fault flag caught), then consistent ones: the
  // levelling stays where it was.
  GnssFilter f(LevelConfig());
  f.Initialize(0.0);
  f.StartLevel(Eigen::Matrix3d::Identity(), Eigen::Vector2d::Zero());
  const double g = f.config().gravity_mps2;
  const Eigen::Vector2d none = Eigen::Vector2d::Zero();
  EXPECT_FALSE(f.UpdateLevel(Window(Eigen::Vector2d(0.5 * kDegToRad, 0.0), none, 0.0, g),
                             Eigen::Vector3d::Zero()));
  EXPECT_EQ(f.level_rad().x(), 0.0);
  for (int k = 0; k < 3; ++k)
    EXPECT_TRUE(f.UpdateLevel(Window(none, none, 0.0, g), Eigen::Vector3d::Zero()));
  EXPECT_EQ(f.level_rejected(), 1);
  EXPECT_EQ(f.level_drifts(), 0);
  EXPECT_LT(std::abs(f.level_rad().x()), 0.01 * kDegToRad);
}

}  // namespace
}  // namespace fusion
