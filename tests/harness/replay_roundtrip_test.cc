// Record/replay round trip: `glio run`'s loop and `glio record` + `glio replay` of the same
// scenario and seed give byte-identical est.tum (and gt.tum), for a ROS1 bag, a ROS 2 MCAP file
// (uncompressed and Zstandard) and a KITTI folder.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "harness/dataset_record.h"
#include "harness/loop.h"
#include "harness/scenario_loader.h"
#include "metrics/metrics.h"
#include "replay/replay.h"
#include "reports/tum_io.h"
#include "tests/datasets/compare.h"

namespace {

namespace fs = std::filesystem;

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// scenarios/quick.yaml cut down to a few seconds in a small orchard with a VLP-16.
harness::Scenario TinyScenario() {
  const std::string text = ReadText(std::string(GLIO_SOURCE_DIR) + "/scenarios/quick.yaml");
  return harness::LoadScenarioText(
      text, "quick.yaml", "quick",
      {"duration_s=4.5", "world.rows=2", "world.row_length_m=12", "robot.standstill_s=1.5",
       "fusion.imu_calibration_s=1.0", "lidar.preset=vlp16",
       // T_W_G's yaw within the 3 s of driving, for the ATE in the GNSS frame.
       "fusion.gnss_yaw_baseline_m=1.5"},
      std::uint64_t{5});
}

struct Format {
  datasets::DatasetFormat format;
  bool zstd;
  const char* name;
};

// gtest prints a parameter into the test's name for ctest; without this it would print the
// struct's bytes, padding and pointer included, so the name would change from build to build.
void PrintTo(const Format& f, std::ostream* os) { *os << f.name; }

class ReplayRoundTrip : public ::testing::TestWithParam<Format> {};

TEST_P(ReplayRoundTrip, EstimateIsByteIdenticalToTheLoop) {
  const harness::Scenario scenario = TinyScenario();
  harness::LoopOptions loop_options;
  loop_options.modes = {fusion::Mode::kGlio};
  const harness::LoopResult loop = harness::RunLoop(scenario, loop_options);
  ASSERT_EQ(loop.modes.size(), 1u);
  ASSERT_GT(loop.modes[0].estimate_orchard.size(), 10u);

  const Format param = GetParam();
  const bool folder = param.format == datasets::DatasetFormat::kKitti;
  const std::string dataset =
      glio_test::TempPath(std::string("roundtrip_loop_") + param.name +
                          (folder ? "" : "." + std::string(ToString(param.format))));
  const std::string out = glio_test::TempPath(std::string("roundtrip_out_") + param.name);
  fs::remove_all(dataset);
  fs::remove_all(out);
  datasets::WriteOptions write;
  write.format = param.format;
  write.zstd = param.zstd;
  harness::RecordSummary summary;
  {
    datasets::DatasetWriter writer(
        dataset, harness::RecordMetadata(scenario, datasets::CloudLayout::kVelodyne), write);
    summary = harness::RecordScenario(scenario, &writer, {});
  }
  EXPECT_EQ(static_cast<int>(summary.scans), loop.scans);

  replay::ReplayOptions options;
  options.dataset = dataset;
  const replay::ReplayResult result = replay::RunReplay(options, scenario.fusion);
  EXPECT_EQ(static_cast<int>(result.read.num_scans), loop.scans);
  EXPECT_EQ(static_cast<int>(result.read.num_imu), loop.imu_messages);
  EXPECT_TRUE(result.read.warnings.empty()) << result.read.warnings.front();
  // The orchard's geodetic origin comes back with the recording, for the ATE in the GNSS frame.
  ASSERT_TRUE(result.metadata.truth_origin.has_value());
  EXPECT_EQ(result.metadata.truth_origin->lat_deg, scenario.world.origin.lat_deg);
  EXPECT_EQ(result.metadata.truth_origin->lon_deg, scenario.world.origin.lon_deg);
  EXPECT_EQ(result.metadata.truth_origin->alt_m, scenario.world.origin.alt_m);
  options.truth_origin = result.metadata.truth_origin;
  const replay::ReplayScore score =
      replay::WriteReplayFolder(out, options, scenario.fusion, result, result.truth);
  EXPECT_TRUE(score.anchored);
  EXPECT_EQ(ReadText(out + "/est.tum"), reports::FormatTum(loop.modes[0].estimate_orchard));
  EXPECT_EQ(ReadText(out + "/gt.tum"), reports::FormatTum(loop.truth));
  // The run folder of `glio run`: report.json with metrics of the one mode.
  const reports::RunReport report = reports::ReadRunReport(out + "/report.json");
  ASSERT_EQ(report.runs.size(), 1u);
  EXPECT_EQ(report.runs[0].first, "glio");
  EXPECT_GT(report.runs[0].second.matched_poses, 10);
  EXPECT_EQ(report.seed, 5u);
  // The ATE in the GNSS frame as the loop scores it (harness/run.cc).
  const reports::Trajectory& gnss_frame = loop.modes[0].estimate_gnss_frame;
  ASSERT_GT(gnss_frame.size(), 10u);
  const metrics::Association a =
      metrics::Associate(loop.truth, gnss_frame, metrics::kDefaultMaxTimeDiff_s);
  const reports::AteBlock expected =
      metrics::ComputeAte(loop.truth.Select(a.gt_index), gnss_frame.Select(a.est_index));
  ASSERT_TRUE(report.runs[0].second.ate_gnss_frame.has_value());
  EXPECT_DOUBLE_EQ(report.runs[0].second.ate_gnss_frame->trans_m.rmse, expected.trans_m.rmse);
  EXPECT_DOUBLE_EQ(report.runs[0].second.ate_gnss_frame->rot_deg.rmse, expected.rot_deg.rmse);
  fs::remove_all(dataset);
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Formats,
                         ReplayRoundTrip,
                         ::testing::Values(Format{datasets::DatasetFormat::kBag, false, "bag"},
                                           Format{datasets::DatasetFormat::kMcap, false, "mcap"},
                                           Format{datasets::DatasetFormat::kMcap, true,
                                                  "mcap_zstd"},
                                           Format{datasets::DatasetFormat::kKitti, false, "kitti"}),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

}  // namespace
