// glio replay: run the fusion core on a recorded dataset, real or simulated, and write the run
// folder `glio run` writes (report.json, est.tum, gt.tum, errors.csv, images) plus replay.json.
#include <fmt/format.h>
#include <tbb/global_control.h>

#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/cli_common.h"
#include "common/input_error.h"
#include "datasets/dataset.h"
#include "datasets/dataset_checks.h"
#include "harness/loop.h"
#include "harness/progress.h"
#include "harness/run.h"
#include "replay/replay.h"

namespace app {
namespace {

struct ReplayArgs {
  std::string dataset;
  std::string config_path;
  std::string gt_path;
  std::string out_dir = "replay_out";
  std::string mode = "glio";
  std::string preset;
  std::string lidar_topic, imu_topic, gnss_topic, truth_topic;
  std::vector<double> truth_origin;  // lat, lon, alt
  int threads = 0;
  bool quiet = false;
};

void Replay(const ReplayArgs& args) {
  fusion::Config config;
  if (!args.config_path.empty()) {
    ScenarioArgs scenario_args;
    scenario_args.path = args.config_path;
    config = LoadScenarioArgs(scenario_args).fusion;  // the fusion.* keys of a scenario file
  }
  config.mode = harness::ParseMode(args.mode);
  std::optional<fusion::Geodetic> truth_origin;
  if (!args.truth_origin.empty()) {
    truth_origin =
        fusion::Geodetic{args.truth_origin[0], args.truth_origin[1], args.truth_origin[2]};
    const std::string error = datasets::ImpossibleTruthOrigin(*truth_origin);
    if (!error.empty()) throw glio::InputError("--truth-origin: " + error);
  }
  std::optional<tbb::global_control> threads;
  if (args.threads > 0) {
    threads.emplace(tbb::global_control::max_allowed_parallelism,
                    static_cast<std::size_t>(args.threads));
  }
  PrepareOutputFolder(args.out_dir, "--out");
  replay::ReplayOptions options;
  options.dataset = args.dataset;
  options.preset = args.preset;
  options.read.lidar_topic = args.lidar_topic;
  options.read.imu_topic = args.imu_topic;
  options.read.gnss_topic = args.gnss_topic;
  options.read.truth_topic = args.truth_topic;
  std::unique_ptr<harness::Progress> progress;
  if (!args.quiet) {
    options.read.on_scan = [&](std::size_t done, std::size_t total) {
      if (!progress) {
        progress = std::make_unique<harness::Progress>("replay " + args.dataset,
                                                       static_cast<double>(total), "scans");
      }
      progress->Update(static_cast<double>(done));
    };
  }
  replay::ReplayResult result;
  reports::Trajectory gt;
  // Unusable input is a glio::InputError (exit code 2), mapped in main.
  result = replay::RunReplay(options, config);
  gt = args.gt_path.empty() ? result.truth
                            : replay::ReadGroundTruthFile(args.gt_path, result.scan_stamps_s,
                                                          result.metadata.extrinsics.T_body_lidar);
  // The dataset's truth_origin is of its own truth only; a --gt file's frame is the user's to name.
  if (truth_origin) {
    options.truth_origin = truth_origin;
  } else if (args.gt_path.empty()) {
    options.truth_origin = result.metadata.truth_origin;
  }
  const double n = static_cast<double>(result.scan_ms.size());
  const std::string speed =
      fmt::format("{:.1f} scans/s", result.fusion_s > 0 ? n / result.fusion_s : 0.0);
  if (progress) progress->Finish(speed);
  const replay::ReplayScore score =
      replay::WriteReplayFolder(args.out_dir, options, config, result, gt);
  for (const std::string& w : result.read.warnings)
    std::fprintf(stderr, "warning: %s\n", glio::OneLine(w).c_str());
  for (const std::string& w : score.warnings)
    std::fprintf(stderr, "warning: %s\n", glio::OneLine(w).c_str());
  if (!args.quiet) {
    std::fputs(harness::FormatSummaryTable(score.report).c_str(), stdout);
    std::printf(
        "%s: %zu scans, %zu IMU, %zu GNSS (%s; point time: %s; extrinsics: %s)\n"
        "fusion %.2f ms/scan, %s, %.2f s fusion, %.2f s total for %.1f s of data\n"
        "wrote %s (est.tum in the %s frame)\n",
        args.dataset.c_str(), result.read.num_scans, result.read.num_imu, result.read.num_gnss,
        datasets::ToString(result.read.format), result.read.point_time_convention.c_str(),
        result.read.extrinsics_source.c_str(), n > 0 ? 1e3 * result.fusion_s / n : 0.0,
        speed.c_str(), result.fusion_s, result.total_s, result.data_s, args.out_dir.c_str(),
        score.anchored ? "truth" : "core's world (W)");
  }
  // A replay that gave no estimate, or a non-finite one, did not work: never exit 0.
  if (result.estimate_world.empty()) {
    throw glio::InputError(
        fmt::format("glio replay: the core produced no estimate from {} ({} scans, "
                    "{} IMU samples; see {}/replay.json)",
                    args.dataset, result.read.num_scans, result.read.num_imu, args.out_dir),
        1);
  }
  for (std::size_t i = 0; i < result.estimate_world.size(); ++i) {
    if (!result.estimate_world.position_m[i].allFinite()) {
      throw glio::InputError(fmt::format("glio replay: the estimate is not finite at t = {:.3f} s",
                                         result.estimate_world.t_s[i]),
                             1);
    }
  }
}

}  // namespace

void RegisterReplay(CLI::App& app) {
  auto args = std::make_shared<ReplayArgs>();
  CLI::App* cmd = app.add_subcommand(
      "replay",
      "Run the fusion core on a recorded dataset (ROS1 bag, ROS 2 MCAP or KITTI-style folder)");
  cmd->add_option("dataset", args->dataset, "Dataset (.bag or .mcap file, or a folder)")
      ->type_name("DATASET")
      ->required();
  cmd->add_option("--config", args->config_path, "Scenario YAML whose fusion.* keys to use")
      ->type_name("FILE");
  cmd->add_option("--gt", args->gt_path,
                  "Ground truth for metrics: TUM (t x y z qx qy qz qw) or KITTI 3x4 per scan "
                  "(default: the dataset's own truth)")
      ->type_name("FILE");
  cmd->add_option("--truth-origin", args->truth_origin,
                  "Geodetic origin of the truth's east-north-up frame, for the ATE in the GNSS "
                  "frame: LAT,LON,ALT (deg, deg, m ellipsoidal; default: the dataset's, which "
                  "glio record writes; none for a --gt file)")
      ->type_name("LAT,LON,ALT")
      ->delimiter(',')
      ->expected(3);
  cmd->add_option("--out", args->out_dir, "Run folder to write (default replay_out)")
      ->type_name("DIR");
  cmd->add_option("--mode", args->mode, "Fusion mode (default glio)")
      ->check(CLI::IsMember({"glio", "lio", "lo", "gnss"}));
  cmd->add_option("--preset", args->preset,
                  "Dataset preset: topic names and extrinsics (used when the data has none)")
      ->check(CLI::IsMember({"nclt", "urbannav", "m2dgr", "orchard"}));
  cmd->add_option("--lidar-topic", args->lidar_topic, "PointCloud2 topic (default: by type)");
  cmd->add_option("--imu-topic", args->imu_topic, "Imu topic (default: by type)");
  cmd->add_option("--gnss-topic", args->gnss_topic, "NavSatFix topic (default: by type)");
  cmd->add_option("--truth-topic", args->truth_topic,
                  "Odometry/PoseStamped ground-truth topic (default: by type)");
  cmd->add_option("--threads", args->threads, "Worker threads (default: all cores)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--quiet", args->quiet, "No progress bar and summary");
  cmd->callback([args] { Replay(*args); });
}

}  // namespace app
