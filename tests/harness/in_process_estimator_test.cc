// Tests the in-process estimator interface of the loop: a trivial user estimator runs beside the
// GLIO core on the same messages, is scored like a built-in mode, and leaves the core's result
// unchanged; an estimator with no poses is a failed mode, not a failed run.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "harness/loop.h"
#include "harness/run.h"
#include "harness/scenario_loader.h"
#include "metrics/metrics.h"

namespace harness {
namespace {

Scenario Tiny() {
  std::ifstream in(std::string(GLIO_SOURCE_DIR) + "/scenarios/quick.yaml");
  std::stringstream text;
  text << in.rdbuf();
  return LoadScenarioText(
      text.str(), "quick.yaml", "quick",
      {"duration_s=6", "world.rows=2", "world.row_length_m=12", "robot.standstill_s=1.5",
       "fusion.imu_calibration_s=1.0", "lidar.preset=vlp16"},
      std::uint64_t{3});
}

// What a StandStill was given (it lives only as long as the loop).
struct Seen {
  int imu = 0;
  int gnss = 0;
};

// Believes it never moves: one identity pose per scan, at the scan's start. Counts its input.
class StandStill : public feed::Estimator {
 public:
  explicit StandStill(Seen* seen) : seen_(seen) {}
  void AddImu(const fusion::ImuSample&) override { ++seen_->imu; }
  void AddGnss(const fusion::GnssFix&) override { ++seen_->gnss; }
  void AddScan(const fusion::PointCloud& cloud) override {
    poses_.push_back({cloud.t_start_s, Eigen::Isometry3d::Identity()});
  }
  std::vector<fusion::StampedPose> Poses() const override { return poses_; }

 private:
  Seen* seen_;
  std::vector<fusion::StampedPose> poses_;
};

class Silent : public feed::Estimator {
 public:
  void AddImu(const fusion::ImuSample&) override {}
  void AddGnss(const fusion::GnssFix&) override {}
  void AddScan(const fusion::PointCloud&) override {}
  std::vector<fusion::StampedPose> Poses() const override { return {}; }
};

TEST(InProcessEstimator, RunsBesideTheCoreOnTheSameMessagesAndIsScored) {
  const Scenario scenario = Tiny();
  LoopOptions alone;
  alone.modes = {fusion::Mode::kGlio};
  const LoopResult reference = RunLoop(scenario, alone);

  LoopOptions with_user = alone;
  Seen seen;
  with_user.in_process.push_back(
      {"still",
       [&seen] { return std::unique_ptr<feed::Estimator>(std::make_unique<StandStill>(&seen)); }});
  const LoopResult loop = RunLoop(scenario, with_user);
  ASSERT_EQ(loop.modes.size(), 2u);
  EXPECT_EQ(seen.imu, loop.imu_messages);
  EXPECT_GT(seen.gnss, 0);
  // The core saw the very same stream: its estimate is bit-identical.
  EXPECT_EQ(reports::FormatTum(loop.modes[0].estimate_orchard),
            reports::FormatTum(reference.modes[0].estimate_orchard));

  const ModeRun& still = loop.modes[1];
  EXPECT_FALSE(still.core_mode.has_value());
  EXPECT_EQ(static_cast<int>(still.estimate_orchard.size()), loop.scans);
  metrics::RunInputs in;
  in.mode = "still";
  in.truth = &loop.truth;
  in.estimate = &still.estimate_orchard;
  in.gnss = still.gnss;
  const metrics::RunMetrics m = metrics::ComputeRunMetrics(in, metrics::MetricsOptions{});
  // Anchored on the truth at its first pose and never moving: its error at each pose is the
  // distance the truth has moved since then.
  const Eigen::Vector3d start =
      metrics::InterpolatePose(loop.truth, still.estimate_orchard.t_s[0]).translation();
  double farthest = 0.0;
  for (const double t : still.estimate_orchard.t_s) {
    farthest =
        std::max(farthest, (metrics::InterpolatePose(loop.truth, t).translation() - start).norm());
  }
  EXPECT_GT(farthest, 1.0);
  EXPECT_NEAR(m.report.ate_anchored.trans_m.max, farthest, 0.02);
}

TEST(InProcessEstimator, NoPosesIsAFailedModeInTheRunFolder) {
  const Scenario scenario = Tiny();
  RunOptions options;
  options.out_dir = (std::filesystem::temp_directory_path() / "glio_in_process_test").string();
  options.modes = {"glio"};
  options.quiet = true;
  options.images = false;
  options.in_process.push_back(
      {"silent", [] { return std::unique_ptr<feed::Estimator>(std::make_unique<Silent>()); }});
  const RunOutcome outcome = RunScenario(scenario, options);
  ASSERT_EQ(outcome.report.runs.size(), 2u);
  EXPECT_TRUE(outcome.report.runs[0].second.passed);
  const reports::ModeReport& silent = outcome.report.runs[1].second;
  EXPECT_FALSE(silent.passed);
  EXPECT_NE(silent.failure.find("match the ground truth"), std::string::npos) << silent.failure;
  EXPECT_FALSE(outcome.report.passed);
  const reports::RunReport back = reports::ReadRunReport(options.out_dir + "/report.json");
  EXPECT_EQ(back.runs[1].second.failure, silent.failure);
}

}  // namespace
}  // namespace harness
