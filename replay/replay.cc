#include "replay/replay.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/units.h"
#include "feed/core_counts.h"
#include "feed/feeder.h"
#include "metrics/metrics.h"
#include "reports/git_commit.h"
#include "reports/run_folder.h"

using glio::units::kDegToRad;

namespace replay {
namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

fusion::Extrinsics Make(const Eigen::Isometry3d& T_body_lidar,
                        const Eigen::Isometry3d& T_body_imu,
                        const Eigen::Isometry3d& T_body_antenna) {
  fusion::Extrinsics e;
  e.T_body_lidar = T_body_lidar;
  e.T_body_imu = T_body_imu;
  e.T_body_antenna = T_body_antenna;
  return e;
}

}  // namespace

std::vector<DatasetPreset> DatasetPresets() {
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  return {
      // NCLT (Carlevaris-Bianco et al., IJRR 2016): body frame x forward, y right, z down.
      // x_body_vel = [0.002, -0.004, -0.957 m, 0.807, 0.166, -90.703 deg] from the dataset's
      // sample script project_vel_to_cam.py; the MS25 IMU is taken at the body origin; the
      // GPS antenna offset is not published with the sample code (body origin). Topics: the
      // names of the usual NCLT-to-bag conversions.
      {"nclt", "/velodyne_points", "/imu/data", "/navsat/fix",
       Make(fusion::MakePose({0.002, -0.004, -0.957}, 0.807 * kDegToRad, 0.166 * kDegToRad,
                             -90.703 * kDegToRad),
            I, I),
       10.0, "NCLT project_vel_to_cam.py (x_body_vel); topics of NCLT bag conversions"},
      // UrbanNav HK (Hsu et al., NAVIGATION 2023), 2020-03-14-16-45-35.bag: body = Xsens IMU;
      // CENTER_LiDAR_T_IMU translation (0, 0, 0.28) and ANTENNA_T_IMU (0, 0.86, -0.31) from the
      // dataset's extrinsic.yaml (same vehicle, HK Medium-Urban-1 file); topics from its README
      // (the 2020-03-14 bag has no NavSatFix: GNSS is RINEX; /ublox_node/fix is the 2019 name).
      {"urbannav", "/velodyne_points", "/imu/data", "/ublox_node/fix",
       Make(fusion::MakePose({0.0, 0.0, 0.28}, 0, 0, 0), I,
            fusion::MakePose({0.0, 0.86, -0.31}, 0, 0, 0)),
       10.0, "IPNL-POLYU/UrbanNavDataset README and UrbanNav-HK-*/extrinsic.yaml"},
      // M2DGR (Yin et al., RA-L 2022), gate_01: body = Handsfree IMU; LiDAR (VLP-32C) at
      // (0.27255, -0.00053, 0.17954) with identity rotation (the authors' LIO-SAM params,
      // "lidar -> IMU"); u-blox antenna at T_lidar_gnss (-0.09825, 0.00582, 0.72673).
      {"m2dgr", "/velodyne_points", "/handsfree/imu", "/ublox/fix",
       Make(fusion::MakePose({0.27255, -0.00053, 0.17954}, 0, 0, 0), I,
            fusion::MakePose({0.27255 - 0.09825, -0.00053 + 0.00582, 0.17954 + 0.72673}, 0, 0, 0)),
       10.0, "SJTU-ViSYS/M2DGR calibration_results.txt, sjtuyinjie/toolkit liosam/params.yaml"},
      // The paper's OrchardSet robot (Table 1) and `glio record` defaults.
      {"orchard", "/points", "/imu/data", "/gnss/fix", fusion::Extrinsics{}, 10.0,
       "Sun et al., Remote Sensing 2024, Table 1"},
  };
}

bool FindDatasetPreset(const std::string& name, DatasetPreset* preset) {
  for (const DatasetPreset& p : DatasetPresets()) {
    if (name == p.name) {
      *preset = p;
      return true;
    }
  }
  return false;
}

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
    for (const fusion::StampedPose& p : estimator->Poses()) {
      result.estimate_world.Push(p.t_s, p.T_world_body.translation(),
                                 Eigen::Quaterniond(p.T_world_body.linear()));
    }
  }
  result.data_s = last_t > first_t ? last_t - first_t : 0.0;
  result.total_s = Since(t0);
  return result;
}

reports::Trajectory ReadGroundTruthFile(const std::string& path,
                                        const std::vector<double>& scan_stamps_s,
                                        const Eigen::Isometry3d& T_body_lidar) {
  std::ifstream in(path);
  if (!in) throw glio::InputError(fmt::format("--gt {}: cannot open the file", path));
  std::stringstream text;
  text << in.rdbuf();
  // The column count of the first data line decides: 8 TUM, 12 KITTI.
  std::istringstream lines(text.str());
  std::string line;
  std::size_t columns = 0;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream cells(line);
    std::string cell;
    while (cells >> cell) ++columns;
    if (columns > 0) break;
  }
  if (columns == 8) {
    try {
      return reports::ParseTum(text.str(), path);
    } catch (const glio::InputError& e) {
      throw glio::InputError(fmt::format("--gt {}", e.what()));
    }
  }
  if (columns != 12) {
    throw glio::InputError(
        fmt::format("--gt {}: expected TUM (8 columns: t x y z qx qy qz qw) or "
                    "KITTI (12 numbers: 3x4 row major), got {} column(s)",
                    path, columns));
  }
  reports::Trajectory out;
  std::istringstream rows(text.str());
  int number = 0;
  std::size_t scan = 0;
  while (std::getline(rows, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream cells(line);
    std::vector<double> v;
    std::string cell;
    while (cells >> cell) {
      char* end = nullptr;
      const double x = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str() || *end != '\0' || !std::isfinite(x)) {
        throw glio::InputError(
            fmt::format("--gt {}:{}: expected a finite number, got '{}'", path, number, cell));
      }
      v.push_back(x);
    }
    if (v.size() != 12) {
      throw glio::InputError(fmt::format("--gt {}:{}: expected 12 numbers (KITTI 3x4), got {}",
                                         path, number, v.size()));
    }
    if (scan >= scan_stamps_s.size()) {
      throw glio::InputError(fmt::format("--gt {}:{}: more KITTI poses than the dataset's {} scans",
                                         path, number, scan_stamps_s.size()));
    }
    Eigen::Isometry3d P = Eigen::Isometry3d::Identity();
    for (int k = 0; k < 12; ++k) P.matrix()(k / 4, k % 4) = v[static_cast<std::size_t>(k)];
    const Eigen::Isometry3d T = T_body_lidar * P * T_body_lidar.inverse();
    out.Push(scan_stamps_s[scan++], T.translation(), Eigen::Quaterniond(T.linear()));
  }
  if (scan != scan_stamps_s.size()) {
    throw glio::InputError(
        fmt::format("--gt {}: {} KITTI poses for {} scans (one per scan expected)", path, scan,
                    scan_stamps_s.size()));
  }
  return out;
}

namespace {

// "quick seed 7" (the source `glio record` writes) -> 7.
std::uint64_t SeedOf(const std::string& source) {
  const auto at = source.rfind(" seed ");
  if (at == std::string::npos) return 0;
  return std::strtoull(source.c_str() + at + 6, nullptr, 10);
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
  score.estimate =
      score.anchored ? metrics::AnchorOnTruth(gt, result.estimate_world) : result.estimate_world;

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
           "gnss_filter_rejected,gnss_nis,reg_sigma_min_m,reg_sigma_max_m,reg_sigma_yaw_deg\n";
    for (const auto& r : result.records) {
      csv << fmt::format("{:.9f},{:.3f},{},{},{},{:d},{},{},{:.3f},{:.6f},{:.6f},{:.6f}\n",
                         r.t_start_s, r.times.total_ms, r.points_in, r.correspondences, r.faults,
                         r.gnss_used, r.gnss_filter_accepted, r.gnss_filter_rejected, r.gnss_nis,
                         r.reg_sigma_min_m, r.reg_sigma_max_m, r.reg_sigma_yaw_deg);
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
