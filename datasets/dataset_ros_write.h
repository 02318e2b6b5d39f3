// The writing of a ROS recording, the same for a ROS1 bag and a ROS 2 MCAP file (layout:
// datasets/dataset.h): the fusion core's messages as ROS message structs, /tf_static and
// /glio/metadata before the first message, /glio/exact_stamps at close, and record ("log") times
// that are the publish times made strictly increasing in write order.
//
// `Output` is the container: `Write(topic, record_ns, msg)` for each message struct written here,
// `Close()`, and `failed()` (true after a write failed; such a writer is not closed again).
#pragma once

#include <fmt/format.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "datasets/dataset_internal.h"

namespace datasets::internal {

ros::Time RosTimeFromNs(std::int64_t ns);  // clamped at 0
sensor_msgs::Imu ImuToRos(const fusion::ImuSample& imu, const DatasetMetadata& metadata);
// header.seq = the satellites used (NavSatFix has no field for them).
sensor_msgs::NavSatFix FixToRos(const fusion::GnssFix& fix, const DatasetMetadata& metadata);
sensor_msgs::PointCloud2 CloudToRos(const fusion::PointCloud& cloud,
                                    const DatasetMetadata& metadata);
nav_msgs::Odometry TruthToRos(const fusion::StampedPose& pose, const DatasetMetadata& metadata);
tf2_msgs::TFMessage ExtrinsicsToTf(const DatasetMetadata& metadata, const ros::Time& stamp);
std_msgs::Float64MultiArray ExactStampsToRos(const std::string& topic,
                                             const std::vector<double>& stamps);

template <class Output>
class RosWriter : public FormatWriter {
 public:
  template <class... Args>
  RosWriter(const std::string& path, const DatasetMetadata& metadata, Args&&... output_args)
      : path_(path), metadata_(metadata), output_(std::forward<Args>(output_args)...) {}

  ~RosWriter() override {
    if (closed_ || output_.failed()) return;
    try {
      Close();
    } catch (const glio::InputError&) {
      // A destructor must not throw; the output drops the partial file.
    }
  }

  void Write(const feed::SensorMessage& message) override {
    // Record time: the publish time, strictly increasing in write order (see dataset.h).
    std::int64_t record_ns = std::max(last_record_ns_ + 1, StampToNs(MessageArrival(message)));
    WriteStatic(record_ns);
    record_ns = std::max(last_record_ns_ + 1, record_ns);
    last_record_ns_ = record_ns;
    if (const auto* imu = std::get_if<fusion::ImuSample>(&message)) {
      output_.Write(metadata_.topics.imu, record_ns, ImuToRos(*imu, metadata_));
      imu_stamps_.push_back(imu->t_s);
    } else if (const auto* gnss = std::get_if<fusion::GnssFix>(&message)) {
      output_.Write(metadata_.topics.gnss, record_ns, FixToRos(*gnss, metadata_));
      gnss_stamps_.push_back(gnss->t_s);
    } else {
      const auto& cloud = std::get<fusion::PointCloud>(message);
      output_.Write(metadata_.topics.lidar, record_ns, CloudToRos(cloud, metadata_));
      lidar_stamps_.push_back(cloud.t_start_s);
    }
  }

  void WriteTruth(const fusion::StampedPose& pose) override {
    const std::int64_t record_ns = std::max<std::int64_t>(1, StampToNs(pose.t_s));
    WriteStatic(record_ns);
    output_.Write(metadata_.topics.truth, record_ns, TruthToRos(pose, metadata_));
    truth_stamps_.push_back(pose.t_s);
  }

  void Close() override {
    if (output_.failed()) {
      throw glio::InputError(fmt::format("{}: not closed after a failed write", path_));
    }
    closed_ = true;
    WriteStatic(std::max<std::int64_t>(1, last_record_ns_ + 1));
    WriteExactStamps();
    output_.Close();
  }

 private:
  // /tf_static and /glio/metadata, once, before the first message.
  void WriteStatic(std::int64_t record_ns) {
    if (wrote_static_) return;
    wrote_static_ = true;
    record_ns = std::max<std::int64_t>(1, record_ns);
    output_.Write(metadata_.topics.tf_static, record_ns,
                  ExtrinsicsToTf(metadata_, RosTimeFromNs(record_ns)));
    std_msgs::String meta;
    meta.data = MetadataToYaml(metadata_);
    output_.Write(metadata_.topics.metadata, record_ns, meta);
    last_record_ns_ = std::max(last_record_ns_, record_ns);
  }

  // ROS time keeps whole nanoseconds, but the simulator's stamps k / rate are not whole
  // nanoseconds: the exact doubles go into kExactStampsTopic, one array per stream, so that a
  // replay feeds the core bit for bit what the simulator gave it. Readers of other tools ignore
  // the topic; ours uses a stamp only where it rounds to the message's header stamp.
  void WriteExactStamps() {
    const std::int64_t record_ns = last_record_ns_ + 1;
    const auto write = [&](const std::string& topic, const std::vector<double>& stamps) {
      if (!stamps.empty()) {
        output_.Write(kExactStampsTopic, record_ns, ExactStampsToRos(topic, stamps));
      }
    };
    write(metadata_.topics.lidar, lidar_stamps_);
    write(metadata_.topics.imu, imu_stamps_);
    write(metadata_.topics.gnss, gnss_stamps_);
    write(metadata_.topics.truth, truth_stamps_);
  }

  std::string path_;
  DatasetMetadata metadata_;
  Output output_;
  bool closed_ = false;
  std::vector<double> lidar_stamps_, imu_stamps_, gnss_stamps_, truth_stamps_;
  std::int64_t last_record_ns_ = 0;
  bool wrote_static_ = false;
};

}  // namespace datasets::internal
