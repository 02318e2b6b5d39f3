// Sensor datasets in and out: the time-ordered message stream of the fusion core as a ROS1 bag,
// a ROS 2 MCAP file or a KITTI-style folder, streamed to and from disk.
//
// ROS1 bag layout (defaults; topics and frame ids are configurable in DatasetMetadata):
//   /points              sensor_msgs/PointCloud2, frame "lidar", one sweep per message; header
//                        stamp = PointCloud::t_start_s; fields by CloudLayout (below)
//   /imu/data            sensor_msgs/Imu, frame "imu"; orientation_covariance[0] = -1 (no
//                        orientation); accel/gyro covariances all zero (unknown)
//   /gnss/fix            sensor_msgs/NavSatFix, frame "gnss"; status none/single/float/fixed ->
//                        STATUS_NO_FIX/FIX/SBAS_FIX/GBAS_FIX; position_covariance = the ENU
//                        covariance (row major), COVARIANCE_TYPE_KNOWN; header.seq = number of
//                        satellites used (NavSatFix has no field for it)
//   /ground_truth/odom   nav_msgs/Odometry, frame "world", child "base_link": T_world_body
//   /tf_static           tf2_msgs/TFMessage: base_link -> lidar, imu, gnss (the Extrinsics)
//   /glio/metadata       std_msgs/String, YAML: lidar model, rate, cloud layout, source, frames,
//                        exact extrinsics, the truth frame's geodetic origin (truth_origin)
//   /glio/exact_stamps   std_msgs/Float64MultiArray, one per stream (lidar, imu, gnss, truth)
//                        at close: layout.dim[0].label = the stream's topic, data = the exact
//                        double stamps in write order (ROS time keeps whole nanoseconds only;
//                        the simulator's stamps k / rate are not). The reader uses a stamp
//                        only where it rounds to the message's header stamp, so a bag edited
//                        by other tools falls back to the header stamps.
// ROS 2 MCAP (datasets/dataset_mcap.cc): the same topics and frames as the bag, the ROS 2 types
// (sensor_msgs/msg/PointCloud2, ...) with ros2msg schemas and CDR messages, in indexed chunks
// (optionally LZ4 or Zstandard) with a summary; log time = the bag's record time; a NavSatFix's
// satellites in the Message record's sequence (ROS 2 headers have no seq); a Metadata record
// "glio" with the metadata YAML.
// Bag record time ("receive time") is the time a driver would publish: the stamp for IMU/GNSS,
// t_start_s + the last point's offset for a sweep, made strictly increasing in write order so
// that reading the bag in record-time order gives back exactly the written message order.
//
// CloudLayout (the per-point time field of the drivers):
//   velodyne (default): x y z intensity float32, ring uint16, time float32, seconds since stamp
//   robosense:          x y z intensity float32, ring uint16, timestamp float64, absolute seconds
//   ouster:             x y z intensity float32, t uint32, nanoseconds since stamp, ring uint16
//   xyzi:               x y z intensity float32 only (no ring, no time: readers fall back to
//                       per-point time from azimuth)
//
// KITTI-style folder (see dataset_kitti.cc for the exact file formats):
//   velodyne/NNNNNN.bin        float32 x, y, z, intensity per point
//   velodyne_times/NNNNNN.bin  N float32 time offsets (s since the scan stamp), then N uint16
//                              rings (N = number of points of velodyne/NNNNNN.bin)
//   times.txt                  scan stamp t_start_s per line (seconds)
//   feed_order.csv             scan,imu_before,gnss_before: the IMU/GNSS lines published
//                              before each scan (the feeding order; without it: publish time)
//   poses.txt                  KITTI 3x4 row-major T_lidar0_lidar(t_start_s) per scan: the LiDAR
//                              pose in the frame of the first scan's LiDAR pose
//   ground_truth.tum           T_world_body at full truth rate (TUM: t x y z qx qy qz qw)
//   imu.csv, gnss.csv          one sample per line, header row
//   calib.yaml                 extrinsics (T_body_lidar, T_body_imu, T_body_antenna), frames,
//                              lidar model, truth_origin (the metadata YAML of the bag)
//
// Stamps round-trip exactly in both formats (bag: /glio/exact_stamps; KITTI: the shortest
// decimal that reads back as the same double), and so does the ground truth (the quaternions
// as stored): replaying a `glio record` dataset feeds the core bit for bit what the loop fed it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "common/input_error.h"
#include "feed/sensor_message.h"
#include "fusion/extrinsics.h"
#include "fusion/types.h"
#include "reports/tum_io.h"

namespace datasets {

// Bad or unusable dataset input is a glio::InputError (common/input_error.h) naming the file and
// what was expected: exit code 2, except a failure of DatasetWriter::Write/WriteTruth/Close (an
// I/O failure while a run writes), exit code 1.

enum class DatasetFormat { kBag, kKitti, kMcap };
enum class CloudLayout { kVelodyne, kRobosense, kOuster, kXyzi };

const char* ToString(DatasetFormat format);
const char* ToString(CloudLayout layout);
// Parses "bag"/"kitti"/"mcap" and "velodyne"/"robosense"/"ouster"/"xyzi"; false on an unknown name.
bool ParseDatasetFormat(const std::string& name, DatasetFormat* format);
bool ParseCloudLayout(const std::string& name, CloudLayout* layout);

struct DatasetTopics {
  std::string lidar = "/points";
  std::string imu = "/imu/data";
  std::string gnss = "/gnss/fix";
  std::string truth = "/ground_truth/odom";
  std::string tf_static = "/tf_static";
  std::string metadata = "/glio/metadata";
};

struct DatasetFrames {
  std::string world = "world";
  std::string body = "base_link";
  std::string lidar = "lidar";
  std::string imu = "imu";
  std::string gnss = "gnss";
};

struct DatasetMetadata {
  fusion::Extrinsics extrinsics;
  DatasetTopics topics;
  DatasetFrames frames;
  std::string lidar_model = "rs_ruby_plus_128";  // sim::LidarConfig::preset or a sensor name
  double lidar_rate_hz = 10.0;
  CloudLayout cloud_layout = CloudLayout::kVelodyne;
  std::string source;  // free text: scenario name and seed, or the original recording
  // The geodetic origin of the truth's frame, east-north-up about it (a simulated recording: the
  // orchard's origin), so that a replay can score the estimate in the GNSS frame; none: unknown.
  std::optional<fusion::Geodetic> truth_origin;
};

// A whole recording in memory (tests, short stretches). Long recordings stream instead.
struct SensorLog {
  DatasetMetadata metadata;
  std::vector<feed::SensorMessage> messages;  // in feeding order
  std::vector<fusion::StampedPose> truth;
};

// Stamp as ROS stores it: rounded to whole nanoseconds. QuantizeStamp(QuantizeStamp(t)) equals
// QuantizeStamp(t) bit for bit.
double QuantizeStamp(double t_s);
// Stamp of a message (IMU/GNSS t_s, sweep t_start_s).
double MessageStamp(const feed::SensorMessage& message);
// Time a driver publishes the message: the stamp for IMU/GNSS, the last point's time for a sweep.
double MessageArrival(const feed::SensorMessage& message);
// Tie-break rank at equal arrival: IMU 0 < GNSS 1 < sweep 2.
int MessageRank(const feed::SensorMessage& message);

struct WriteOptions {
  DatasetFormat format = DatasetFormat::kBag;
  bool lz4 = false;   // bag or MCAP chunks LZ4-compressed
  bool zstd = false;  // MCAP chunks Zstandard-compressed (MCAP only)
};

// Streams messages to a bag file, an MCAP file or a KITTI-style folder. Messages are written in the
// order given (the feeding order); truth poses may be interleaved. Throws glio::InputError on I/O
// errors.
class DatasetWriter {
 public:
  DatasetWriter(const std::string& path,
                const DatasetMetadata& metadata,
                const WriteOptions& options);
  ~DatasetWriter();
  DatasetWriter(const DatasetWriter&) = delete;
  DatasetWriter& operator=(const DatasetWriter&) = delete;

  void Write(const feed::SensorMessage& message);
  void WriteTruth(const fusion::StampedPose& pose);
  // Flushes and closes; called by the destructor if not called before.
  void Close();

  std::size_t num_messages() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

void WriteDataset(const std::string& path, const SensorLog& log, const WriteOptions& options);

// Topic selection for reading a bag; empty = found by message type (the only topic of that
// type, else the metadata's default topic name, else the topic with the most messages).
struct ReadOptions {
  std::string lidar_topic;
  std::string imu_topic;
  std::string gnss_topic;
  std::string truth_topic;
  // Used when the dataset carries no extrinsics (no /tf_static, no calib.yaml).
  fusion::Extrinsics default_extrinsics;
  bool has_default_extrinsics = false;
  // Sweep period used for per-point times from azimuth when a cloud has none.
  double default_scan_period_s = 0.1;
  // Called after each LiDAR message is read with the number read so far and the total.
  std::function<void(std::size_t done, std::size_t total)> on_scan;
};

// What the reader found and what it had to repair; every repair is counted.
struct ReadReport {
  DatasetFormat format = DatasetFormat::kBag;
  std::string lidar_topic, imu_topic, gnss_topic, truth_topic;
  std::string point_time_convention;  // e.g. "field 'time' float32, relative, seconds"
  std::string extrinsics_source;      // "/tf_static", "calib.yaml", "preset/default"
  std::size_t num_scans = 0, num_imu = 0, num_gnss = 0, num_truth = 0;
  std::size_t nan_points_dropped = 0;
  std::size_t scans_without_point_time = 0;  // per-point time filled from azimuth
  std::size_t scans_without_ring = 0;        // ring filled with 0
  std::size_t non_monotonic_dropped = 0;     // messages whose stamp did not increase per topic
  std::size_t empty_scans_dropped = 0;
  std::size_t impossible_imu_dropped = 0;          // non-finite or far beyond any IMU's range
  std::size_t impossible_point_times_dropped = 0;  // points whose time is far outside the sweep
  std::size_t exact_stamps = 0;       // stamps taken from /glio/exact_stamps (bags of glio record)
  std::vector<std::string> warnings;  // one line per kind of repair, with its count
};

using MessageSink = std::function<void(const feed::SensorMessage&)>;

// Reads a bag file, an MCAP file (by its magic bytes or a .mcap name) or a KITTI-style folder (a
// directory) and calls
// `sink` for every message in feeding order, holding at most one sweep in memory. Fills
// `metadata` (extrinsics, frames, lidar model) and `truth` when not null. Throws glio::InputError
// for data that cannot be used (missing/truncated file, no LiDAR topic, unknown field layout).
ReadReport ReadDataset(const std::string& path,
                       const ReadOptions& options,
                       const MessageSink& sink,
                       DatasetMetadata* metadata,
                       std::vector<fusion::StampedPose>* truth);

// As ReadDataset, with the truth as the trajectory it was recorded as (the stored quaternions,
// normalised by Trajectory::Push; exact stamps): bit for bit the truth `glio run` holds.
ReadReport ReadDatasetTrajectory(const std::string& path,
                                 const ReadOptions& options,
                                 const MessageSink& sink,
                                 DatasetMetadata* metadata,
                                 reports::Trajectory* truth);

// Reads the whole dataset into memory.
SensorLog ReadSensorLog(const std::string& path,
                        const ReadOptions& options,
                        ReadReport* report = nullptr);

}  // namespace datasets
