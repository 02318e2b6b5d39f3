// Tests the honest metrics: anchored ATE beside the aligned one, posyaw alignment, the
// ill-conditioned alignment detector, 0 s outages, recovery per returning GNSS state and the
// per-mode traits (no recovery for modes without GNSS).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "common/units.h"
#include "metrics/metrics.h"

using glio::units::kDegToRad;
using glio::units::kPi;

namespace metrics {
namespace {

Eigen::Quaterniond Yaw(double rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitZ()));
}

// A serpentine: 3 lanes of 30 m, 3.5 m apart, driven back and forth at 1 m/s, 10 Hz.
Trajectory Serpentine() {
  Trajectory gt;
  double t = 0.0;
  for (int lane = 0; lane < 3; ++lane) {
    const bool forward = lane % 2 == 0;
    for (int i = 0; i <= 300; ++i, t += 0.1) {
      const double x = forward ? 0.1 * i : 30.0 - 0.1 * i;
      gt.Push(t, Eigen::Vector3d(x, 3.5 * lane, 0.0), Yaw(forward ? 0.0 : kPi));
    }
  }
  return gt;
}

// 100 m straight along x, with a deterministic 2 cm wiggle across and up (the noise of a row).
Trajectory StraightRow() {
  Trajectory gt;
  for (int i = 0; i <= 1000; ++i) {
    const double x = 0.1 * i;
    gt.Push(0.1 * i, Eigen::Vector3d(x, 0.02 * std::sin(1.3 * x), 0.02 * std::cos(0.7 * x)),
            Eigen::Quaterniond::Identity());
  }
  return gt;
}

// Every pose of `in` mapped by the rigid motion (R, t).
Trajectory Moved(const Trajectory& in, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Trajectory out;
  const Eigen::Quaterniond q(R);
  for (std::size_t i = 0; i < in.size(); ++i) {
    out.Push(in.t_s[i], R * in.position_m[i] + t, q * in.rotation[i]);
  }
  return out;
}

TEST(MetricsHonest, PosYawRecoversYawAndTranslationExactly) {
  const Trajectory gt = Serpentine();
  const Eigen::Matrix3d R = Yaw(0.4).toRotationMatrix();
  const Trajectory est = Moved(gt, R.transpose(), Eigen::Vector3d(2.0, -1.0, 0.3));
  const Similarity S = PosYaw(est.position_m, gt.position_m);
  EXPECT_NEAR(RotationAngleRad(S.R_gt_est * R.transpose()), 0.0, 1e-9);
  const reports::AteBlock ate = ComputeAte(gt, AlignTrajectory(gt, est, AlignMode::kPosYaw));
  EXPECT_LT(ate.trans_m.max, 1e-9);
  EXPECT_LT(ate.rot_deg.max, 1e-6);
}

TEST(MetricsHonest, PosYawLeavesRollAndPitchErrorsVisible) {
  // The estimate believes the plane tilted by 2 deg of roll (positions and attitudes alike):
  // se3 rotates the tilt away, posyaw cannot, so the 2 deg stay in its rotation error.
  const Trajectory gt = Serpentine();
  const Eigen::Matrix3d tilt =
      Eigen::AngleAxisd(2.0 * kDegToRad, Eigen::Vector3d::UnitX()).matrix();
  const Trajectory est = Moved(gt, tilt, Eigen::Vector3d::Zero());
  const reports::AteBlock se3 = ComputeAte(gt, AlignTrajectory(gt, est, AlignMode::kSe3));
  const reports::AteBlock posyaw = ComputeAte(gt, AlignTrajectory(gt, est, AlignMode::kPosYaw));
  EXPECT_LT(se3.rot_deg.max, 1e-6);
  EXPECT_NEAR(posyaw.rot_deg.median, 2.0, 1e-6);
  EXPECT_GT(posyaw.trans_m.max, 0.05);  // 3.5 m across x sin(2 deg) ~ 0.12 m at the far lane
}

TEST(MetricsHonest, StraightLineIsIllConditionedForSe3AndSerpentineIsNot) {
  const Trajectory row = StraightRow();
  const AlignmentCondition c =
      AlignmentConditionOf(row.position_m, row.position_m, AlignMode::kSe3);
  EXPECT_TRUE(c.ill_conditioned);
  EXPECT_LT(c.spread_ratio, 1e-3);
  EXPECT_NE(c.warning.find("ill-conditioned se3"), std::string::npos) << c.warning;
  // Yaw needs no second direction: posyaw on the row is fine.
  EXPECT_FALSE(
      AlignmentConditionOf(row.position_m, row.position_m, AlignMode::kPosYaw).ill_conditioned);
  const Trajectory s = Serpentine();
  const AlignmentCondition cs = AlignmentConditionOf(s.position_m, s.position_m, AlignMode::kSe3);
  EXPECT_FALSE(cs.ill_conditioned) << cs.spread_ratio;
  EXPECT_TRUE(cs.warning.empty());
  // Hand-computed spread ratio of the serpentine: y is 0, 3.5, 7 in equal thirds (variance
  // 49/6 m^2); x is uniform on [0, 30] (variance ~ 75 m^2, discretely 75.25): sqrt(8.17/75.25).
  EXPECT_NEAR(cs.spread_ratio, std::sqrt((49.0 / 6.0) / 75.25), 2e-3);
}

TEST(MetricsHonest, StandingStillIsIllConditionedForPosYaw) {
  Trajectory still;
  for (int i = 0; i < 50; ++i) {
    still.Push(0.1 * i, Eigen::Vector3d(0.01 * std::sin(i), 0.01 * std::cos(i), 0.0),
               Eigen::Quaterniond::Identity());
  }
  EXPECT_TRUE(
      AlignmentConditionOf(still.position_m, still.position_m, AlignMode::kPosYaw).ill_conditioned);
  EXPECT_FALSE(
      AlignmentConditionOf(still.position_m, still.position_m, AlignMode::kNone).ill_conditioned);
}

TEST(MetricsHonest, AnchoredAteBesideTheAlignedOne) {
  // A constant (0.3, 0.4, 0) offset: anchored 0.5 m, se3-aligned 0.
  const Trajectory gt = Serpentine();
  const Trajectory est = Moved(gt, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.3, 0.4, 0.0));
  MetricsOptions options;
  options.align = AlignMode::kSe3;
  const TrajectoryMetrics m = EvaluateTrajectories(gt, est, options);
  EXPECT_NEAR(m.ate_anchored.trans_m.rmse, 0.5, 1e-12);
  EXPECT_NEAR(m.ate_anchored.trans_m.min, 0.5, 1e-12);
  EXPECT_LT(m.ate.trans_m.rmse, 1e-9);
  EXPECT_FALSE(m.condition.ill_conditioned);
}

TEST(MetricsHonest, AnchorKeepsTheLevellingOfAnEstimatorWithAnIMU) {
  // An estimate that is right in position and heading but whose first pose is tilted by 1 mrad
  // (a static calibration's levelling error) against a truth whose first pose is tilted too.
  const Eigen::Isometry3d truth0 = [] {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitY()))
                     .toRotationMatrix();
    T.translation() = Eigen::Vector3d(3.0, 4.0, 1.0);
    return T;
  }();
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(1e-3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  Trajectory truth, estimate;
  truth.Push(0.0, truth0.translation(), Eigen::Quaterniond(truth0.linear()));
  truth.Push(1.0, truth0.translation() + Eigen::Vector3d(80.0, 0.0, 0.0),
             Eigen::Quaterniond(truth0.linear()));
  // In its own frame: turned by 1.2 rad about z and offset, with the tilt on its attitude.
  const Eigen::Matrix3d Rw = Eigen::AngleAxisd(-1.2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d pw(-2.0, 7.0, 0.5);
  for (int i = 0; i < 2; ++i) {
    estimate.Push(truth.t_s[i], Rw * truth.position_m[i] + pw,
                  Eigen::Quaterniond(Rw * tilt * truth.rotation[i].toRotationMatrix()));
  }
  // Position and heading: the estimate's positions land on the truth's (to the 4e-6 rad the tilt
  // moves the heading of a pitched body by, 0.3 mm over the leg), its tilt stays.
  const Trajectory yaw = AnchorOnTruth(truth, estimate, Anchor::kPositionYaw);
  for (int i = 0; i < 2; ++i) EXPECT_LT((yaw.position_m[i] - truth.position_m[i]).norm(), 1e-3);
  EXPECT_NEAR(yaw.rotation[0].angularDistance(truth.rotation[0]), 1e-3, 1e-6);
  // The whole pose: the first attitude is the truth's, and the 80 m leg is turned by the tilt.
  const Trajectory pose = AnchorOnTruth(truth, estimate, Anchor::kPose);
  EXPECT_LT(pose.rotation[0].angularDistance(truth.rotation[0]), 1e-9);
  EXPECT_NEAR((pose.position_m[1] - truth.position_m[1]).norm(), 0.08, 0.005);
  EXPECT_EQ(DefaultAnchor(true), Anchor::kPositionYaw);
  EXPECT_EQ(DefaultAnchor(false), Anchor::kPose);
}

// Epochs every 0.1 s over [0, 40]: fixed, none in [10, 20), then `back` from 20 on.
std::vector<GnssEpochRecord> OutageEpochs(fusion::GnssStatus back) {
  std::vector<GnssEpochRecord> out;
  for (int i = 0; i <= 400; ++i) {
    GnssEpochRecord e;
    e.t_s = 0.1 * i;
    e.status = e.t_s < 10.0 - 1e-9   ? fusion::GnssStatus::kFixed
               : e.t_s < 20.0 - 1e-9 ? fusion::GnssStatus::kNone
                                     : back;
    out.push_back(e);
  }
  return out;
}

TEST(MetricsHonest, RecoveryThresholdFollowsTheReturningState) {
  // Error 0.02 m before, 0.6 m at the return, settling to 0.3 m: the float fixes that come back
  // are good to dm, so recovery is against max(2 x 0.02, 0.5) = 0.5 m; with fixed ones it is
  // against 0.10 m and never happens.
  std::vector<double> t, e;
  for (int i = 0; i <= 400; ++i) {
    const double ti = 0.1 * i;
    t.push_back(ti);
    e.push_back(ti < 10.0 ? 0.02 : ti <= 20.0 ? 0.6 : std::max(0.3, 0.6 - 0.15 * (ti - 20.0)));
  }
  const std::vector<OutageInterval> scheduled = {OutageInterval{10.0, 20.0, "scheduled"}};
  const OutageOptions options;
  const auto back_float =
      DetectGnssOutages(OutageEpochs(fusion::GnssStatus::kFloat), scheduled, options);
  ASSERT_EQ(back_float.size(), 1u);
  EXPECT_EQ(back_float[0].return_status, fusion::GnssStatus::kFloat);
  const reports::OutageScore f = ScoreOutage(back_float[0], t, e, options);
  EXPECT_EQ(f.return_status, "float");
  EXPECT_NEAR(f.recovery_threshold_m, 0.5, 1e-12);
  ASSERT_TRUE(f.recovery_s.has_value());
  EXPECT_NEAR(*f.recovery_s, 0.7, 1e-6);  // 0.6 - 0.15 x 0.7 = 0.495 < 0.5
  const auto back_fixed =
      DetectGnssOutages(OutageEpochs(fusion::GnssStatus::kFixed), scheduled, options);
  const reports::OutageScore x = ScoreOutage(back_fixed[0], t, e, options);
  EXPECT_NEAR(x.recovery_threshold_m, 0.10, 1e-12);
  EXPECT_TRUE(x.recovery_scored);
  EXPECT_FALSE(x.recovery_s.has_value());
}

TEST(MetricsHonest, ZeroSecondOutageIsTheSameWindowWithoutOutage) {
  // A 0 s outage at 15 s: its max error is the error there (0.07 m), not 0, and nothing is to
  // be recovered.
  std::vector<GnssEpochRecord> epochs;
  std::vector<double> t, e;
  for (int i = 0; i <= 300; ++i) {
    GnssEpochRecord g;
    g.t_s = 0.1 * i;
    g.status = fusion::GnssStatus::kFixed;
    epochs.push_back(g);
    t.push_back(0.1 * i);
    e.push_back(0.05 + 0.02 * std::exp(-std::pow(0.1 * i - 15.0, 2)));
  }
  const auto out = DetectGnssOutages(epochs, {OutageInterval{15.0, 15.0, "scheduled"}}, {});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].cause, "none");
  const reports::OutageScore s = ScoreOutage(out[0], t, e, OutageOptions{});
  EXPECT_NEAR(s.max_error_m, 0.07, 1e-9);
  EXPECT_FALSE(s.recovery_scored);
  EXPECT_FALSE(s.recovery_s.has_value());
}

TEST(MetricsHonest, ModesWithoutGnssGetNoRecoveryAndAnAlignedHeadline) {
  const Trajectory gt = Serpentine();
  const Trajectory est = Moved(gt, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.2, 0.0));
  for (const char* mode : {"glio", "lio", "lo", "my_estimator"}) {
    RunInputs in;
    in.mode = mode;
    in.truth = &gt;
    in.estimate = &est;
    in.gnss = OutageEpochs(fusion::GnssStatus::kFixed);
    in.scheduled_outages = {OutageInterval{10.0, 20.0, "scheduled"}};
    const RunMetrics m = ComputeRunMetrics(in, MetricsOptions{});
    const ModeTraits traits = TraitsOf(mode);
    ASSERT_EQ(m.report.gnss_outages.size(), 1u) << mode;
    EXPECT_EQ(m.report.gnss_outages[0].recovery_scored, traits.uses_gnss) << mode;
    EXPECT_EQ(m.report.headline, traits.uses_gnss ? "anchored" : "aligned") << mode;
    EXPECT_EQ(m.report.align, traits.uses_imu ? "posyaw" : "se3") << mode;
    EXPECT_NEAR(m.report.ate_anchored.trans_m.rmse, 0.2, 1e-12) << mode;
    EXPECT_LT(m.report.ate.trans_m.rmse, 1e-9) << mode;
    EXPECT_NEAR(m.report.Headline().trans_m.rmse, traits.uses_gnss ? 0.2 : 0.0, 1e-9) << mode;
  }
}

TEST(MetricsHonest, ReportJsonKeepsTheNewBlocks) {
  reports::RunReport r;
  reports::ModeReport m;
  m.headline = "anchored";
  m.ate_anchored.trans_m.rmse = 0.25;
  m.align = "posyaw";
  m.alignment.singular_values = {3.0, 0.001, 0.0};
  m.alignment.spread_ratio = 0.018;
  m.alignment.ill_conditioned = true;
  m.alignment.warning = "ill";
  m.passed = false;
  reports::OutageScore o;
  o.return_status = "float";
  o.recovery_scored = false;
  m.gnss_outages.push_back(o);
  r.runs.emplace_back("glio", m);
  const reports::RunReport back =
      reports::RunReportFromJson(nlohmann::ordered_json::parse(reports::FormatRunReport(r)), "x");
  const reports::ModeReport& b = back.runs.at(0).second;
  EXPECT_EQ(b.headline, "anchored");
  EXPECT_EQ(b.ate_anchored.trans_m.rmse, 0.25);
  EXPECT_EQ(b.align, "posyaw");
  EXPECT_EQ(b.alignment.singular_values.size(), 3u);
  EXPECT_TRUE(b.alignment.ill_conditioned);
  EXPECT_FALSE(b.passed);
  EXPECT_EQ(b.gnss_outages.at(0).return_status, "float");
  EXPECT_FALSE(b.gnss_outages.at(0).recovery_scored);
}

}  // namespace
}  // namespace metrics
