#include "replay/replay.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <variant>

#include "common/seconds_since.h"
#include "feed/core_counts.h"
#include "feed/feeder.h"
#include "metrics/metrics.h"
#include "metrics/mode_traits.h"
#include "replay/gnss_frame.h"
#include "reports/git_commit.h"
#include "reports/run_folder.h"

namespace replay {
using Clock = std::chrono::steady_clock;

ReplayResult RunReplay(const ReplayOptions& options, const fusion::Config& config) {
  const Clock::time_point t0 = Clock::now();
  ReplayResult result;
  datasets::ReadOptions read = options.read;
  if (!options.preset.empty()) {
    DatasetPreset preset{};
    if (!FindDatasetPreset(options.preset, &preset)) {
      throw glio::InputError(
          fmt::format("--preset {}: expected nclt, urbannav, m2dgr or orchard", options.preset));
    }
    // The preset's extrinsics are used only when the dataset carries none (no /glio/metadata,
    // /tf_static or calib.yaml); its topic names are the defaults the reader prefers.
    read.default_extrinsics = preset.extrinsics;
    read.has_default_extrinsics = true;
    result.metadata.topics.lidar = preset.lidar_topic;
    result.metadata.topics.imu = preset.imu_topic;
    result.metadata.topics.gnss = preset.gnss_topic;
    result.metadata.lidar_rate_hz = preset.lidar_rate_hz;
  }
  // The reader fills the metadata (extrinsics) before the first message: build the core then.
  std::unique_ptr<feed::OdometryEstimator> estimator;
  feed::Feeder feeder;
  double first_t = std::numeric_limits<double>::infinity();
  double last_t = -first_t;
  const auto sink = [&](const feed::SensorMessage& m) {
    if (!estimator) {
      estimator = std::make_unique<feed::OdometryEstimator>(config, result.metadata.extrinsics);
      feeder.Add({estimator.get(), &result.gnss, &result.fusion_s, {}});
    }
    first_t = std::min(first_t, datasets::MessageStamp(m));
    last_t = std::max(last_t, datasets::MessageArrival(m));
    feeder.Feed(m, datasets::MessageArrival(m));
    if (const auto* cloud = std::get_if<fusion::PointCloud>(&m)) {
      result.scan_stamps_s.push_back(cloud->t_start_s);
    }
  };
  result.read =
      datasets::ReadDatasetTrajectory(options.dataset, read, sink, &result.metadata, &result.truth);
  if (estimator) {
    estimator->Flush();
    const fusion::Odometry& odometry = *estimator->Core();
    result.records = odometry.Records();
    result.scan_ms = feed::ScanTimesMs(result.records);
    result.faults = odometry.Faults();
    result.gnss_counts = odometry.GnssCounts();
    result.gnss_origin = odometry.GnssOrigin();
    result.poses = estimator->Poses();
    for (const fusion::StampedPose& p : result.poses) {
      result.estimate_world.Push(p.t_s, p.T_world_body.translation(),
                                 Eigen::Quaterniond(p.T_world_body.linear()));
    }
  }
  result.data_s = last_t > first_t ? last_t - first_t : 0.0;
  result.total_s = glio::SecondsSince(t0);
  return result;
}

namespace {

// "quick seed 7" (the source `glio record` writes) -> 7.
std::uint64_t SeedOf(const std::string& source) {
  const auto at = source.rfind(" seed ");
  if (at == std::string::npos) return 0;
  return std::strtoull(source.c_str() + at + 6, nullptr, 10);
}

// The ATE in the GNSS frame, as the loop scores it (harness/run.cc): the core's scan poses
// through its own T_W_G into the truth's frame, no anchor, no alignment.
void AddGnssFrameAte(const ReplayOptions& options,
                     const ReplayResult& result,
                     const std::string& mode,
                     const reports::Trajectory& gt,
                     reports::ModeReport* report,
                     std::vector<std::string>* warnings) {
  if (!metrics::TraitsOf(mode).uses_gnss) return;
  if (!options.truth_origin) {
    warnings->push_back(
        "no ATE in the GNSS frame: the truth's geodetic origin is unknown (give --truth-origin "
        "LAT,LON,ALT)");
    return;
  }
  if (!result.gnss_origin) return;  // the core never used a fix
  const reports::Trajectory est =
      EstimateInGnssFrame(result.poses, result.records, *result.gnss_origin, *options.truth_origin);
  report->ate_gnss_frame = GnssFrameAte(gt, est);
}

void WriteReplayJson(const std::string& path,
                     const ReplayOptions& options,
                     const fusion::Config& config,
                     const ReplayResult& result,
                     const ReplayScore& score) {
  const datasets::ReadReport& rr = result.read;
  double sum_ms = 0.0;
  for (double ms : result.scan_ms) sum_ms += ms;
  const double n = static_cast<double>(result.scan_ms.size());
  nlohmann::ordered_json j;
  j["command"] = "replay";
  j["dataset"] = options.dataset;
  j["mode"] = fusion::ToString(config.mode);
  j["preset"] = options.preset;
  j["source"] = result.metadata.source;
  j["est_frame"] = score.anchored ? "truth (anchored by the first pose)" : "W (core world frame)";
  j["input"] = {{"format", ToString(rr.format)},
                {"lidar_topic", rr.lidar_topic},
                {"imu_topic", rr.imu_topic},
                {"gnss_topic", rr.gnss_topic},
                {"truth_topic", rr.truth_topic},
                {"point_time", rr.point_time_convention},
                {"extrinsics", rr.extrinsics_source},
                {"lidar_model", result.metadata.lidar_model},
                {"scans", rr.num_scans},
                {"imu", rr.num_imu},
                {"gnss", rr.num_gnss},
                {"truth", rr.num_truth},
                {"exact_stamps", rr.exact_stamps},
                {"nan_points_dropped", rr.nan_points_dropped},
                {"scans_without_point_time", rr.scans_without_point_time},
                {"scans_without_ring", rr.scans_without_ring},
                {"non_monotonic_dropped", rr.non_monotonic_dropped},
                {"empty_scans_dropped", rr.empty_scans_dropped},
                {"impossible_imu_dropped", rr.impossible_imu_dropped},
                {"impossible_point_times_dropped", rr.impossible_point_times_dropped},
                {"warnings", rr.warnings}};
  j["timing"] = {{"scans_processed", result.scan_ms.size()},
                 {"mean_scan_ms", n > 0 ? sum_ms / n : 0.0},
                 {"scans_per_s", result.fusion_s > 0 ? n / result.fusion_s : 0.0},
                 {"fusion_s", result.fusion_s},
                 {"total_s", result.total_s},
                 {"data_s", result.data_s}};
  j["metric_warnings"] = score.warnings;
  reports::WriteFileAtomic(path, j.dump(2) + "\n");
}

}  // namespace

ReplayScore WriteReplayFolder(const std::string& out_dir,
                              const ReplayOptions& options,
                              const fusion::Config& config,
                              const ReplayResult& result,
                              const reports::Trajectory& gt) {
  std::filesystem::create_directories(out_dir);
  ReplayScore score;
  const std::string mode = fusion::ToString(config.mode);
  // Anchor as the loop does: the first estimated pose onto the truth at its time.
  score.anchored = !gt.empty() && !result.estimate_world.empty();
  score.estimate = score.anchored ? metrics::AnchorOnTruth(
                                        gt, result.estimate_world,
                                        metrics::DefaultAnchor(metrics::TraitsOf(mode).uses_imu))
                                  : result.estimate_world;

  reports::RunReport& report = score.report;
  report.scenario = result.metadata.source.empty()
                        ? std::filesystem::path(options.dataset).filename().string()
                        : result.metadata.source;
  report.seed = SeedOf(result.metadata.source);
  report.git = reports::GitCommit();
  reports::ModeReport mode_report;
  std::vector<reports::ErrorRow> errors;
  bool scored = false;
  if (score.anchored) {
    metrics::RunInputs inputs;
    inputs.mode = mode;
    inputs.truth = &gt;
    inputs.estimate = &score.estimate;
    inputs.gnss = result.gnss;
    inputs.scan_ms = result.scan_ms;
    inputs.wall_s = result.total_s;
    inputs.sim_s = result.data_s;
    try {
      metrics::RunMetrics m = metrics::ComputeRunMetrics(inputs, metrics::MetricsOptions{});
      mode_report = m.report;
      errors = std::move(m.errors);
      scored = true;
      AddGnssFrameAte(options, result, mode, gt, &mode_report, &score.warnings);
    } catch (const glio::InputError& e) {
      score.warnings.push_back(fmt::format("no metrics: {}", e.what()));
    }
  } else if (result.estimate_world.empty()) {
    score.warnings.push_back(fmt::format(
        "no metrics: the core produced no estimate ({} scans, {} IMU samples fed; {} truth "
        "poses)",
        result.read.num_scans, result.read.num_imu, gt.size()));
  } else {
    score.warnings.push_back("no metrics: the dataset has no ground truth (give --gt FILE)");
  }
  if (!scored) {
    mode_report.gnss = metrics::CountGnss(result.gnss);
    mode_report.timing = metrics::ComputeTiming(result.scan_ms, result.total_s, result.data_s);
  }
  feed::FillCoreCounts(result.faults, result.gnss_counts, result.records, &mode_report);
  report.runs.emplace_back(mode, mode_report);
  report.passed = true;

  // Replay-only files first, then the run folder (report.json last marks a finished run).
  {
    std::ofstream csv(out_dir + "/scans.csv");
    csv << "t_start_s,total_ms,points_in,correspondences,faults,gnss_used,gnss_filter_accepted,"
           "gnss_filter_rejected,gnss_nis,reg_sigma_min_m,reg_sigma_max_m,reg_sigma_yaw_deg,"
           "points_registration,icp_iterations,tau_m,icp_ms\n";
    for (const auto& r : result.records) {
      csv << fmt::format(
          "{:.9f},{:.3f},{},{},{},{:d},{},{},{:.3f},{:.6f},{:.6f},{:.6f},{},{},{:.4f},{:.3f}\n",
          r.t_start_s, r.times.total_ms, r.points_in, r.correspondences, r.faults, r.gnss_used,
          r.gnss_filter_accepted, r.gnss_filter_rejected, r.gnss_nis, r.reg_sigma_min_m,
          r.reg_sigma_max_m, r.reg_sigma_yaw_deg, r.points_registration, r.icp_iterations, r.tau_m,
          r.times.icp_ms);
    }
    if (!csv) throw std::runtime_error(fmt::format("{}/scans.csv: write failed", out_dir));
  }
  WriteReplayJson(out_dir + "/replay.json", options, config, result, score);
  reports::RunFolder folder;
  folder.report = report;
  folder.truth = gt;
  folder.estimates.emplace_back(mode, score.estimate);
  folder.errors = std::move(errors);
  reports::WriteRunFolder(out_dir, folder, nullptr);
  return score;
}

}  // namespace replay
