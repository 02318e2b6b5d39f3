// Tests metrics/metrics_rows and metrics_outages: lane membership, row-switch events, lateral
// error, outage detection, recovery time, drift, GNSS counts and the ComputeRunMetrics rows.
#include <gtest/gtest.h>

#include <cmath>

#include "metrics/metrics.h"

namespace metrics {
namespace {

// Three straight lanes along x from 0 to 50 m at y = 0, 3.5, 7.
std::vector<worlds::Lane> Lanes() {
  std::vector<worlds::Lane> lanes;
  for (int i = 0; i < 3; ++i) {
    worlds::Lane lane;
    lane.index = i;
    for (int k = 0; k <= 10; ++k) lane.centre_line.emplace_back(5.0 * k, 3.5 * i);
    lanes.push_back(lane);
  }
  return lanes;
}

TEST(MetricsRows, NearestLaneAndHeadland) {
  const auto lanes = Lanes();
  const LaneProjection a = NearestLane(lanes, {10.0, 2.0});
  EXPECT_EQ(a.lane, 1);
  EXPECT_NEAR(a.distance_m, 1.5, 1e-12);
  EXPECT_TRUE(a.inside);
  EXPECT_FALSE(NearestLane(lanes, {-2.0, 3.5}).inside);  // beyond the row start
  EXPECT_FALSE(NearestLane(lanes, {52.0, 0.0}).inside);  // beyond the row end
  EXPECT_TRUE(NearestLane(lanes, {50.0, 7.0}).inside);
}

// Truth drives lane 0 from x = -5 (headland) to 45 at 1 m/s, 10 Hz; the estimate is offset in y
// by offset(t).
template <class F>
std::vector<RowSample> Drive(F offset) {
  Trajectory gt, est;
  for (int i = 0; i <= 500; ++i) {
    const double t = 0.1 * i;
    gt.Push(t, Eigen::Vector3d(t - 5.0, 0.0, 0.0), Eigen::Quaterniond::Identity());
    est.Push(t, Eigen::Vector3d(t - 5.0, offset(t), 0.0), Eigen::Quaterniond::Identity());
  }
  return ClassifyRows(Lanes(), gt, est);
}

TEST(MetricsRows, EventsNeedHalfASecondAndHeadlandEventsAreFlagged) {
  // Mismatch (estimate 2 m to the left: lane 1) for t in [20, 20.4] (0.5 s counted from the
  // first stamp to the stamp that ends it: 20.0 .. 20.5 -> event) and [30, 30.3] (too short),
  // and just after the row entry at t = 5 ([5.5, 7]: at the headland).
  const auto samples = Drive([](double t) {
    const bool a = t >= 19.95 && t < 20.45;
    const bool b = t >= 29.95 && t < 30.25;
    const bool c = t >= 5.45 && t < 6.95;
    return a || b || c ? 2.0 : 0.1;
  });
  const reports::RowSwitchBlock b = ScoreRowSwitches(samples, RowOptions{});
  ASSERT_EQ(b.count, 2);
  EXPECT_NEAR(b.events[0].t_start_s, 5.5, 1e-9);
  EXPECT_TRUE(b.events[0].at_headland);
  EXPECT_NEAR(b.events[1].t_start_s, 20.0, 1e-9);
  EXPECT_NEAR(b.events[1].t_end_s, 20.5, 1e-9);
  EXPECT_EQ(b.events[1].true_row, 0);
  EXPECT_EQ(b.events[1].est_row, 1);
  EXPECT_FALSE(b.events[1].at_headland);
  EXPECT_EQ(b.headland_count, 1);
  // In-row poses: t in [5, 50] -> 451; mismatched 5 + 3 + 15 = 23.
  EXPECT_NEAR(b.row_correct_fraction, 1.0 - 23.0 / 451.0, 1e-9);
  EXPECT_NEAR(b.lateral_err_m.median, 0.1, 1e-9);
  EXPECT_NEAR(b.lateral_err_m.max, 2.0, 1e-9);
}

TEST(MetricsRows, HeadlandPosesAreNotScored) {
  // The estimate is in another lane only while the truth is in the headland (t < 5).
  const auto samples = Drive([](double t) { return t < 4.9 ? 3.5 : 0.0; });
  const reports::RowSwitchBlock b = ScoreRowSwitches(samples, RowOptions{});
  EXPECT_EQ(b.count, 0);
  EXPECT_DOUBLE_EQ(b.row_correct_fraction, 1.0);
  EXPECT_EQ(samples.front().true_lane, -1);
}

std::vector<GnssEpochRecord> Epochs(double t_end,
                                    const std::vector<std::pair<double, double>>& gaps) {
  std::vector<GnssEpochRecord> out;
  for (int i = 0; 0.1 * i <= t_end + 1e-9; ++i) {
    GnssEpochRecord e;
    e.t_s = 0.1 * i;
    e.status = fusion::GnssStatus::kFixed;
    for (const auto& [a, b] : gaps) {
      if (e.t_s >= a - 1e-9 && e.t_s < b - 1e-9) e.status = fusion::GnssStatus::kSingle;
    }
    e.accepted = e.status == fusion::GnssStatus::kFixed;
    out.push_back(e);
  }
  return out;
}

TEST(MetricsOutages, DetectsCanopyGapsAndExtendsScheduledOnes) {
  // Unusable: [10, 11.5) (too short), [20, 23) canopy, [40, 62) scheduled [40, 60] + re-fix.
  const auto epochs = Epochs(80.0, {{10.0, 11.5}, {20.0, 23.0}, {40.0, 62.0}});
  const auto out =
      DetectGnssOutages(epochs, {OutageInterval{40.0, 60.0, "scheduled"}}, OutageOptions{});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].cause, "canopy");
  EXPECT_NEAR(out[0].start_s, 20.0, 1e-9);
  EXPECT_NEAR(out[0].end_s, 23.0, 1e-9);
  EXPECT_EQ(out[1].cause, "scheduled");
  EXPECT_NEAR(out[1].end_s, 62.0, 1e-9);
  const reports::GnssCounts c = CountGnss(epochs);
  EXPECT_EQ(c.epochs, 801);
  EXPECT_EQ(c.single, 15 + 30 + 220);
  EXPECT_EQ(c.fixed + c.single, c.epochs);
  EXPECT_EQ(c.accepted, c.fixed);
  EXPECT_EQ(c.rejected, c.single);
}

TEST(MetricsOutages, RecoveryTimeMaxErrorAndNeverRecovering) {
  // Error 0.02 m before, ramps to 0.5 m during [10, 20], then decays by 0.1 m/s from 0.475 m:
  // it is below max(2 x 0.02, 0.10) = 0.10 m from t = 23.8 on: recovery 3.8 s.
  std::vector<double> t, e;
  for (int i = 0; i <= 400; ++i) {
    const double ti = 0.1 * i;
    t.push_back(ti);
    double v = 0.02;
    if (ti >= 10.0 && ti <= 20.0) v = 0.02 + 0.048 * (ti - 10.0);
    if (ti > 20.0) v = std::max(0.02, 0.475 - 0.1 * (ti - 20.0));
    e.push_back(v);
  }
  const reports::OutageScore s =
      ScoreOutage(OutageInterval{10.0, 20.0, "scheduled"}, t, e, OutageOptions{});
  EXPECT_NEAR(s.pre_rmse_m, 0.02, 1e-12);
  EXPECT_NEAR(s.recovery_threshold_m, 0.10, 1e-12);
  EXPECT_NEAR(s.max_error_m, 0.5, 1e-9);
  EXPECT_NEAR(s.error_at_end_m, 0.5, 1e-9);
  EXPECT_NEAR(s.duration_s, 10.0, 1e-12);
  ASSERT_TRUE(s.recovery_s.has_value());
  EXPECT_NEAR(*s.recovery_s, 3.8, 1e-6);
  // A spike at t = 24.5 restarts the 1 s hold: recovery becomes 24.6 - 20.
  e[245] = 0.3;
  EXPECT_NEAR(
      *ScoreOutage(OutageInterval{10.0, 20.0, "scheduled"}, t, e, OutageOptions{}).recovery_s, 4.6,
      1e-6);
  // Never below the threshold after the outage: null.
  for (std::size_t i = 200; i < e.size(); ++i) e[i] = 0.5;
  EXPECT_FALSE(ScoreOutage(OutageInterval{10.0, 20.0, "scheduled"}, t, e, OutageOptions{})
                   .recovery_s.has_value());
}

TEST(MetricsOutages, DriftPerHundredMetres) {
  // 250 m straight; the estimate overshoots 2 % along the path: every 100 m stretch is 2 % off.
  Trajectory gt, est;
  for (int i = 0; i <= 2500; ++i) {
    gt.Push(0.1 * i, Eigen::Vector3d(0.1 * i, 0, 0), Eigen::Quaterniond::Identity());
    est.Push(0.1 * i, Eigen::Vector3d(0.102 * i, 0, 0), Eigen::Quaterniond::Identity());
  }
  EXPECT_NEAR(DriftPctPer100m(gt, est), 2.0, 1e-6);
  EXPECT_NEAR(DriftPctPer100m(gt, gt), 0.0, 1e-12);
}

TEST(MetricsRun, ComputeRunMetricsFillsEveryBlockAndErrorRows) {
  Trajectory gt, est;
  for (int i = 0; i <= 400; ++i) {
    const double t = 0.1 * i;
    const Eigen::Vector3d p(t, 0.2 * std::sin(0.5 * t), 0.0);
    gt.Push(t, p, Eigen::Quaterniond::Identity());
    est.Push(t + 0.001, p + Eigen::Vector3d(0.0, 0.05, 0.0), Eigen::Quaterniond::Identity());
  }
  const auto lanes = Lanes();
  RunInputs in;
  in.truth = &gt;
  in.estimate = &est;
  in.lanes = &lanes;
  in.gnss = Epochs(40.0, {{15.0, 25.0}});
  in.scheduled_outages = {OutageInterval{15.0, 25.0, "scheduled"}};
  in.scan_ms = {10.0, 20.0, 30.0};
  in.wall_s = 10.0;
  in.sim_s = 40.0;
  const RunMetrics m = ComputeRunMetrics(in, MetricsOptions{});
  EXPECT_EQ(m.report.matched_poses, 401);
  EXPECT_LT(m.report.ate.trans_m.rmse, 1e-9);  // a pure offset, removed by se3 alignment
  EXPECT_EQ(m.report.row_switches.count, 0);
  EXPECT_NEAR(m.report.row_switches.lateral_err_m.mean, 0.05, 1e-9);
  ASSERT_EQ(m.report.gnss_outages.size(), 1u);
  EXPECT_NEAR(m.report.gnss_outages[0].max_error_m, 0.05, 1e-9);
  EXPECT_NEAR(m.report.timing.realtime_factor, 4.0, 1e-12);
  EXPECT_NEAR(m.report.timing.scan_ms_median, 20.0, 1e-12);
  ASSERT_EQ(m.errors.size(), 401u);
  EXPECT_NEAR(m.errors[0].trans_err_m, 0.05, 1e-9);  // unaligned error in the orchard frame
  EXPECT_EQ(m.errors[200].gnss_state, "single");
  EXPECT_EQ(m.errors[300].gnss_state, "fixed");
  EXPECT_EQ(m.errors[100].true_lane, 0);
}

}  // namespace
}  // namespace metrics
