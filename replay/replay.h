// Replay: runs fusion::Odometry on a recorded dataset (ROS1 bag, ROS 2 MCAP or KITTI-style
// folder), real or simulated, feeding it the messages in the dataset's order, the order the loop
// feeds. Not real-time-bound; measures the per-scan and total time.
//
// The run folder is the one `glio run` writes (reports/run_folder.h: report.json of schema
// glio.report/1, gt.tum, est.tum, errors.csv, images, index.html), plus replay.json (what the
// reader found and repaired: topics, point-time convention, warnings, timing) and scans.csv.
// Frames of est.tum: with ground truth (the dataset's truth or --gt) the estimate is anchored in
// the truth frame by its first pose, as `glio run` anchors it in the orchard frame
// (metrics/metrics_anchor.h, AnchorToTruth); without truth it is the core's world frame W (origin
// at the start).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "datasets/dataset.h"
#include "fusion/config.h"
#include "fusion/extrinsics.h"
#include "fusion/odometry.h"
#include "metrics/metrics_outages.h"
#include "reports/report_json.h"
#include "reports/tum_io.h"

namespace replay {

// Published topic names and extrinsics of a public dataset (the paper's Table 3 runs).
struct DatasetPreset {
  const char* name;
  const char* lidar_topic;
  const char* imu_topic;
  const char* gnss_topic;
  fusion::Extrinsics extrinsics;
  double lidar_rate_hz;
  const char* source;  // where the values come from
};

// nclt, urbannav, m2dgr, orchard; see replay_presets.cc for the sources.
std::vector<DatasetPreset> DatasetPresets();
// False when `name` is not a preset.
bool FindDatasetPreset(const std::string& name, DatasetPreset* preset);

struct ReplayOptions {
  std::string dataset;
  std::string preset;          // empty: none
  datasets::ReadOptions read;  // topic overrides, progress callback
  // The geodetic origin of the truth's frame (east-north-up about it), for the ATE in the GNSS
  // frame (report.json: ate_gnss_frame): the dataset's truth_origin, or --truth-origin.
  std::optional<fusion::Geodetic> truth_origin;
};

struct ReplayResult {
  datasets::ReadReport read;
  datasets::DatasetMetadata metadata;
  reports::Trajectory estimate_world;           // the core's scan poses, its world frame W
  std::vector<fusion::StampedPose> poses;       // the same poses
  std::optional<fusion::Geodetic> gnss_origin;  // the core's GNSS origin (G), once it had one
  reports::Trajectory truth;                   // from the dataset (its frame), empty if it has none
  std::vector<double> scan_stamps_s;           // t_start_s of every scan fed, in order
  std::vector<metrics::GnssEpochRecord> gnss;  // every fix fed, with the core's health decision
  std::vector<double> scan_ms;                 // fusion time per processed scan
  std::vector<fusion::ScanRecord> records;
  fusion::FaultCounters faults;
  fusion::GnssCounters gnss_counts;
  double fusion_s = 0.0;  // time inside the core
  double total_s = 0.0;   // reading + fusion
  double data_s = 0.0;    // time spanned by the dataset's messages
};

// Reads the dataset and runs one core with `config` (its mode included). Throws glio::InputError on
// unusable input.
ReplayResult RunReplay(const ReplayOptions& options, const fusion::Config& config);

// Reads a --gt file: TUM ("t x y z qx qy qz qw", body poses) or KITTI (12 numbers per line, the
// 3x4 T_lidar0_lidar of each scan, stamped with `scan_stamps_s` and turned into body poses
// with T_body_lidar). The format is chosen by the column count. Throws glio::InputError naming the
// file and line.
reports::Trajectory ReadGroundTruthFile(const std::string& path,
                                        const std::vector<double>& scan_stamps_s,
                                        const Eigen::Isometry3d& T_body_lidar);

struct ReplayScore {
  reports::RunReport report;
  reports::Trajectory estimate;  // est.tum: anchored in the truth frame, else W
  bool anchored = false;
  std::vector<std::string> warnings;  // metrics that could not be computed, and why
};

// Scores the replay against `gt` (may be empty: no metrics, the estimate stays in W) and
// writes the run folder into out_dir. Throws std::runtime_error on I/O failure.
ReplayScore WriteReplayFolder(const std::string& out_dir,
                              const ReplayOptions& options,
                              const fusion::Config& config,
                              const ReplayResult& result,
                              const reports::Trajectory& gt);

}  // namespace replay
