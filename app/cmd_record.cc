// glio record: write a scenario's simulated sensor data as a dataset (ROS1 bag, ROS 2 MCAP or
// KITTI-style folder), streamed to disk message by message in the order the simulator publishes
// them.
#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "app/cli_common.h"
#include "datasets/dataset.h"
#include "harness/dataset_record.h"
#include "harness/progress.h"

namespace app {
namespace {

struct RecordArgs {
  ScenarioArgs scenario;
  std::string out_path;
  std::string format = "bag";
  std::string layout = "velodyne";
  bool lz4 = false;
  bool zstd = false;
  bool quiet = false;
};

void Record(const RecordArgs& args) {
  datasets::WriteOptions options;
  datasets::ParseDatasetFormat(args.format, &options.format);
  if (args.zstd && options.format != datasets::DatasetFormat::kMcap) {
    throw glio::InputError(
        fmt::format("--zstd: only --format mcap has Zstandard chunks (got --format {})",
                    args.format),
        2);
  }
  if (args.lz4 && args.zstd)
    throw glio::InputError("--lz4 and --zstd: choose one chunk compression", 2);
  const harness::Scenario scenario = LoadScenarioArgs(args.scenario);
  options.lz4 = args.lz4;
  options.zstd = args.zstd;
  datasets::CloudLayout layout = datasets::CloudLayout::kVelodyne;
  datasets::ParseCloudLayout(args.layout, &layout);
  const datasets::DatasetMetadata metadata = harness::RecordMetadata(scenario, layout);
  // A path that cannot be created is bad input (exit 2); a failure while writing is not (1): the
  // writer's glio::InputError carries its exit code to main.
  datasets::DatasetWriter writer(args.out_path, metadata, options);
  harness::Progress progress("record " + scenario.name, scenario.duration_s, "sim s");
  const harness::RecordSummary summary =
      harness::RecordScenario(scenario, &writer, [&](double t_s, std::size_t scans) {
        if (!args.quiet) progress.Update(t_s, fmt::format("{} scans", scans));
      });
  if (!args.quiet) progress.Finish(fmt::format("{} scans", summary.scans));
  std::fprintf(
      stderr, "glio record: wrote %s: %zu messages, %zu scans, %zu truth poses (%s, %s layout%s)\n",
      args.out_path.c_str(), summary.messages, summary.scans, summary.truth, args.format.c_str(),
      args.layout.c_str(),
      args.lz4    ? ", LZ4"
      : args.zstd ? ", zstd"
                  : "");
}

}  // namespace

void RegisterRecord(CLI::App& app) {
  auto args = std::make_shared<RecordArgs>();
  CLI::App* cmd = app.add_subcommand(
      "record",
      "Write the simulated sensor data as a dataset (ROS1 bag, ROS 2 MCAP, KITTI-style folder)");
  AddScenarioArgs(cmd, &args->scenario, /*path_required=*/true);
  cmd->add_option("--out", args->out_path, "Dataset to write (a .bag or .mcap file or a folder)")
      ->type_name("PATH")
      ->required();
  cmd->add_option(
         "--format", args->format,
         "Dataset format: bag (ROS1, default), mcap (ROS 2, CDR; opens in Foxglove), kitti")
      ->check(CLI::IsMember({"bag", "mcap", "kitti"}));
  cmd->add_option("--cloud-layout", args->layout,
                  "PointCloud2 per-point time layout: velodyne (time f32 s relative, default), "
                  "robosense (timestamp f64 s absolute), ouster (t u32 ns relative), xyzi (none)")
      ->check(CLI::IsMember({"velodyne", "robosense", "ouster", "xyzi"}));
  cmd->add_flag("--lz4", args->lz4, "LZ4-compress the bag or MCAP chunks");
  cmd->add_flag("--zstd", args->zstd, "Zstandard-compress the MCAP chunks");
  cmd->add_flag("--quiet", args->quiet, "No progress bar");
  cmd->callback([args] { Record(*args); });
}

}  // namespace app
