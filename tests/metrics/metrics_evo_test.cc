// Tests metrics/metrics_{associate,align,ate,rpe,kitti,stats}: hand-computed cases of evo's and
// the KITTI devkit's conventions, and properties (alignment invariance, q vs -q, sim3 scale).
#include <gtest/gtest.h>

#include <cmath>

#include "common/units.h"
#include "metrics/metrics.h"
#include "worlds/rng.h"

using glio::units::kPi;

namespace metrics {
namespace {

Trajectory Make(const std::vector<double>& t, const std::vector<Eigen::Vector3d>& p) {
  Trajectory out;
  for (std::size_t i = 0; i < t.size(); ++i) out.Push(t[i], p[i], Eigen::Quaterniond::Identity());
  return out;
}

// A wiggly 3-D path with varying heading, n poses at 10 Hz.
Trajectory Path(int n, worlds::Rng& rng) {
  Trajectory out;
  for (int i = 0; i < n; ++i) {
    const double s = 0.1 * i;
    const Eigen::Vector3d p(2.0 * s, 3.0 * std::sin(0.3 * s), 0.2 * std::cos(0.7 * s));
    const Eigen::Quaterniond q(
        Eigen::AngleAxisd(0.3 * s + 0.01 * rng.Normal(), Eigen::Vector3d::UnitZ()) *
        Eigen::AngleAxisd(0.05 * std::sin(s), Eigen::Vector3d::UnitX()));
    out.Push(s, p, q);
  }
  return out;
}

// The estimate: the path with noise on positions and rotations.
Trajectory Noisy(const Trajectory& gt, worlds::Rng& rng, double sigma_m, double sigma_rad) {
  Trajectory out;
  for (std::size_t i = 0; i < gt.size(); ++i) {
    const Eigen::Vector3d dp(rng.Normal(), rng.Normal(), rng.Normal());
    const Eigen::Vector3d dr(rng.Normal(), rng.Normal(), rng.Normal());
    const Eigen::Quaterniond dq(Eigen::AngleAxisd(sigma_rad * dr.norm(), dr.normalized()));
    out.Push(gt.t_s[i], gt.position_m[i] + sigma_m * dp, gt.rotation[i] * dq);
  }
  return out;
}

Eigen::Isometry3d RandomRigid(worlds::Rng& rng) {
  const Eigen::Vector3d axis =
      Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(3.0 * rng.Normal(), axis).toRotationMatrix();
  T.translation() = Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()) * 50.0;
  return T;
}

Trajectory Transform(const Eigen::Isometry3d& T, double scale, const Trajectory& in) {
  Trajectory out;
  const Eigen::Quaterniond q(T.linear());
  for (std::size_t i = 0; i < in.size(); ++i) {
    out.Push(in.t_s[i], T.linear() * (scale * in.position_m[i]) + T.translation(),
             q * in.rotation[i]);
  }
  return out;
}

TEST(MetricsStats, HandComputed) {
  // Values 1, 2, 3, 4: mean 2.5, median (2+3)/2, rmse sqrt(30/4), std sqrt(1.25) (divides by n).
  const Stats s = ComputeStats({4.0, 1.0, 3.0, 2.0});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(7.5));
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_EQ(s.n, 4);
  EXPECT_DOUBLE_EQ(ComputeStats({5.0, 1.0, 3.0}).median, 3.0);
  EXPECT_EQ(ComputeStats({}).n, 0);
  EXPECT_DOUBLE_EQ(Quantile({0.0, 10.0}, 0.95), 9.5);
}

TEST(MetricsAssociate, NearestFirstOnTieInclusiveThreshold) {
  // gt has more poses, so the estimate is walked. est 1.005 is 0.005 from both 1.00 and 1.01:
  // the first (1.00) wins. est 2.01 is exactly 0.01 from 2.00: kept (inclusive). est 3.02 has
  // no gt within 0.01: dropped. est 1.006 matches 1.01 again (pairs need not be one-to-one).
  const std::vector<double> gt_t = {0.0, 1.0, 1.01, 2.0, 3.0, 4.0};
  const std::vector<double> est_t = {1.005, 1.006, 2.01, 3.02};
  std::vector<Eigen::Vector3d> z6(6, Eigen::Vector3d::Zero()), z4(4, Eigen::Vector3d::Zero());
  const Association a = Associate(Make(gt_t, z6), Make(est_t, z4), 0.01);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a.est_index, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(a.gt_index, (std::vector<int>{1, 2, 3}));
}

TEST(MetricsAssociate, EqualCountsWalkTheEstimateAndUnsortedMatchesBruteForce) {
  // Same count: the estimate is walked, so gt index 0 may be used twice.
  std::vector<Eigen::Vector3d> z3(3, Eigen::Vector3d::Zero());
  const Association a = Associate(Make({0.0, 5.0, 10.0}, z3), Make({0.001, 0.002, 10.0}, z3), 0.01);
  EXPECT_EQ(a.gt_index, (std::vector<int>{0, 0, 2}));
  // Sorted and unsorted lookups agree with a brute-force first argmin (duplicates included).
  worlds::Rng rng(7);
  std::vector<double> other;
  for (int i = 0; i < 200; ++i) other.push_back(std::floor(rng.Uniform() * 50.0) * 0.1);
  std::vector<double> sorted = other;
  std::sort(sorted.begin(), sorted.end());
  std::vector<double> walk;
  for (int i = 0; i < 300; ++i) walk.push_back(rng.Uniform() * 6.0 - 0.5);
  for (const std::vector<double>* o : {&other, &sorted}) {
    const std::vector<int> got = NearestStampIndices(walk, *o);
    for (std::size_t i = 0; i < walk.size(); ++i) {
      int best = 0;
      for (std::size_t j = 1; j < o->size(); ++j) {
        if (std::abs((*o)[j] - walk[i]) <
            std::abs((*o)[static_cast<std::size_t>(best)] - walk[i])) {
          best = static_cast<int>(j);
        }
      }
      ASSERT_EQ(got[i], best) << "sample " << i;
    }
  }
}

TEST(MetricsAlign, KnownRigidOffsetGivesZeroSe3Error) {
  worlds::Rng rng(11);
  for (int sample = 0; sample < 10; ++sample) {
    const Trajectory gt = Path(80, rng);
    const Trajectory est = Transform(RandomRigid(rng), 1.0, gt);
    MetricsOptions options;
    const TrajectoryMetrics m = EvaluateTrajectories(gt, est, options);
    EXPECT_LT(m.ate.trans_m.max, 1e-9) << "sample " << sample;
    EXPECT_LT(m.ate.rot_deg.max, 1e-6) << "sample " << sample;
    EXPECT_LT(m.rpe.trans_m.max, 1e-9) << "sample " << sample;
    EXPECT_NEAR(m.alignment.scale, 1.0, 0.0);
  }
}

TEST(MetricsAlign, Sim3RecoversScaleAndSe3DoesNot) {
  worlds::Rng rng(12);
  const Trajectory gt = Path(100, rng);
  const Trajectory est = Transform(RandomRigid(rng), 0.5, gt);
  MetricsOptions options;
  options.align = AlignMode::kSim3;
  const TrajectoryMetrics m = EvaluateTrajectories(gt, est, options);
  EXPECT_NEAR(m.alignment.scale, 2.0, 1e-9);
  EXPECT_LT(m.ate.trans_m.max, 1e-9);
  EXPECT_LT(m.ate.rot_deg.max, 1e-6);  // the scale never touches rotations
  options.align = AlignMode::kSe3;
  EXPECT_GT(EvaluateTrajectories(gt, est, options).ate.trans_m.rmse, 0.5);
}

TEST(MetricsAlign, HandComputedUmeyamaWithReflectionCase) {
  // x: a planar square; y = x rotated by 90 deg about z and shifted by (1, 2, 3).
  const std::vector<Eigen::Vector3d> x = {{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  std::vector<Eigen::Vector3d> y;
  for (const auto& p : x)
    y.push_back(Eigen::Vector3d(-p.y(), p.x(), p.z()) + Eigen::Vector3d(1, 2, 3));
  const Similarity S = Umeyama(x, y, true);
  Eigen::Matrix3d Rz;
  Rz << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  EXPECT_LT((S.R_gt_est - Rz).norm(), 1e-12);
  EXPECT_LT((S.t_gt_est_m - Eigen::Vector3d(1, 2, 3)).norm(), 1e-12);
  EXPECT_NEAR(S.scale, 1.0, 1e-12);
  EXPECT_NEAR(S.R_gt_est.determinant(), 1.0, 1e-12);  // planar: a proper rotation, no mirror
  // Collinear points: degenerate rank, as evo refuses.
  EXPECT_THROW(Umeyama({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, false),
               glio::InputError);
}

TEST(MetricsAlign, MetricsInvariantUnderRigidTransformOfTheEstimate) {
  worlds::Rng rng(13);
  for (int sample = 0; sample < 8; ++sample) {
    const Trajectory gt = Path(120, rng);
    const Trajectory est = Noisy(gt, rng, 0.05, 0.01);
    const Trajectory moved = Transform(RandomRigid(rng), 1.0, est);
    MetricsOptions options;
    const TrajectoryMetrics a = EvaluateTrajectories(gt, est, options);
    const TrajectoryMetrics b = EvaluateTrajectories(gt, moved, options);
    EXPECT_NEAR(a.ate.trans_m.rmse, b.ate.trans_m.rmse, 1e-9 * a.ate.trans_m.rmse) << sample;
    EXPECT_NEAR(a.ate.rot_deg.rmse, b.ate.rot_deg.rmse, 1e-7 * a.ate.rot_deg.rmse) << sample;
    EXPECT_NEAR(a.rpe.trans_m.rmse, b.rpe.trans_m.rmse, 1e-9 * a.rpe.trans_m.rmse) << sample;
    EXPECT_EQ(a.rpe.trans_m.n, b.rpe.trans_m.n) << sample;
  }
}

TEST(MetricsAte, QuaternionSignDoesNotMatter) {
  worlds::Rng rng(14);
  const Trajectory gt = Path(50, rng);
  const Trajectory est = Noisy(gt, rng, 0.02, 0.02);
  Trajectory flipped = est;
  for (auto& q : flipped.rotation) q.coeffs() = -q.coeffs();
  MetricsOptions options;
  options.align = AlignMode::kNone;
  const TrajectoryMetrics a = EvaluateTrajectories(gt, est, options);
  const TrajectoryMetrics b = EvaluateTrajectories(gt, flipped, options);
  EXPECT_DOUBLE_EQ(a.ate.rot_deg.rmse, b.ate.rot_deg.rmse);
  EXPECT_NEAR(a.rpe.rot_deg.rmse, b.rpe.rot_deg.rmse, 1e-9);
}

TEST(MetricsAte, HandComputedTranslationAndSmallAngle) {
  // est offset by (3, 4, 0): error 5 m at every pose; a 1e-7 rad yaw is measured accurately.
  Trajectory gt, est;
  for (int i = 0; i < 4; ++i) {
    gt.Push(i, Eigen::Vector3d(i, i * i, 0), Eigen::Quaterniond::Identity());
    est.Push(i, Eigen::Vector3d(i + 3, i * i + 4, 0),
             Eigen::Quaterniond(Eigen::AngleAxisd(1e-7, Eigen::Vector3d::UnitZ())));
  }
  const reports::AteBlock b = ComputeAte(gt, est);
  EXPECT_DOUBLE_EQ(b.trans_m.rmse, 5.0);
  EXPECT_NEAR(b.rot_deg.mean, 1e-7 * 180.0 / kPi, 1e-15);
  EXPECT_NEAR(RotationAngleRad(Eigen::AngleAxisd(3.0, Eigen::Vector3d::UnitX()).toRotationMatrix()),
              3.0, 1e-12);
}

TEST(MetricsRpe, PairsByFramesAndByPath) {
  // Positions along x: 0, 0.4, 0.8, 1.3, 1.5, 2.6, 2.7. Unit m, delta 1: sums 0.4, 0.8, 1.3 ->
  // record 3 (reset); 0.2, 1.3 -> record 5; 0.1 -> dropped. Pairs: (3, 5).
  const std::vector<double> xs = {0, 0.4, 0.8, 1.3, 1.5, 2.6, 2.7};
  std::vector<Eigen::Vector3d> p;
  std::vector<double> t;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    p.emplace_back(xs[i], 0, 0);
    t.push_back(static_cast<double>(i));
  }
  const Trajectory tr = Make(t, p);
  EXPECT_EQ(RpePairs(tr, 1.0, RpeUnit::kMeters), (std::vector<std::pair<int, int>>{{3, 5}}));
  EXPECT_EQ(RpePairs(tr, 3.0, RpeUnit::kFrames),
            (std::vector<std::pair<int, int>>{{0, 3}, {3, 6}}));
}

TEST(MetricsRpe, HandComputedError) {
  // gt moves 1 m along x per frame; est moves 1.1 m: every frame pair errs by 0.1 m.
  Trajectory gt, est;
  for (int i = 0; i < 5; ++i) {
    gt.Push(i, Eigen::Vector3d(i, 0, 0), Eigen::Quaterniond::Identity());
    est.Push(i, Eigen::Vector3d(1.1 * i, 0, 0), Eigen::Quaterniond::Identity());
  }
  const reports::RpeBlock b = ComputeRpe(gt, est, 1, RpeUnit::kFrames);
  EXPECT_EQ(b.trans_m.n, 4);
  EXPECT_NEAR(b.trans_m.mean, 0.1, 1e-12);
  EXPECT_NEAR(b.trans_m.std, 0.0, 1e-12);
  EXPECT_EQ(b.unit, "f");
}

TEST(MetricsKitti, HandComputedScaleError) {
  // gt: 1 m per frame along x for 401 frames; est: 1.01 m per frame (1 % scale drift).
  // Segment of length L from frame f ends at frame f + L + 1 (strictly beyond); its error is
  // 0.01 (L + 1) m, so t_err = 0.01 (L + 1) / L. Starts 0, 10, ...: L = 100 fits for f <= 299
  // (30 starts), 200 for f <= 199 (20), 300 for f <= 99 (10); 400 never (needs frame 401).
  Trajectory gt, est;
  for (int i = 0; i <= 400; ++i) {
    gt.Push(i, Eigen::Vector3d(i, 0, 0), Eigen::Quaterniond::Identity());
    est.Push(i, Eigen::Vector3d(1.01 * i, 0, 0), Eigen::Quaterniond::Identity());
  }
  const reports::KittiBlock b = ComputeKitti(gt, est);
  EXPECT_EQ(b.segments, 60);
  const double expect =
      100.0 * (30 * 0.01 * 101 / 100 + 20 * 0.01 * 201 / 200 + 10 * 0.01 * 301 / 300) / 60.0;
  ASSERT_TRUE(b.t_err_pct.has_value());
  EXPECT_NEAR(*b.t_err_pct, expect, 1e-9);
  EXPECT_NEAR(*b.r_err_deg_per_100m, 0.0, 1e-9);
  // Too short for 100 m: null figures.
  EXPECT_FALSE(ComputeKitti(gt.Select({0, 1, 2}), est.Select({0, 1, 2})).t_err_pct.has_value());
}

TEST(MetricsEvaluate, TooFewMatchesIsAnError) {
  std::vector<Eigen::Vector3d> z3(3, Eigen::Vector3d::Zero());
  EXPECT_THROW(EvaluateTrajectories(Make({0, 1, 2}, z3), Make({10, 11, 12}, z3), MetricsOptions{}),
               glio::InputError);
}

}  // namespace
}  // namespace metrics
