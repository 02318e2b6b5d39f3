// The reading of a ROS recording, the same for a ROS1 bag and a ROS 2 MCAP file: topics found by
// type, metadata and extrinsics (/glio/metadata, else /tf_static, else the fallback), exact
// stamps, then one pass over the sensor and truth topics in time order, with the repairs of
// datasets/dataset.h counted in the ReadReport.
//
// `Source` is the container: it lists its topics (`std::map<std::string, TopicInfo> Topics()`,
// types named "pkg/Type") and visits the messages of some topics in time order
// (`Visit(topics, fn)`, fn(topic, message) returning false to stop), where a message converts to
// a ROS message struct with `message.template instantiate<M>()` (a null pointer when the message
// is not of type M), as rosbag::MessageInstance does.
#pragma once

#include <fmt/format.h>
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include <map>
#include <string>
#include <vector>

#include "datasets/dataset_internal.h"
#include "datasets/dataset_ros_decode.h"

namespace datasets::internal {

// Metadata: exact extrinsics from /glio/metadata, else /tf_static (false: neither); frame ids as
// the sensor messages carry them.
template <class Source>
bool ReadRosMetadata(Source& source,
                     const std::map<std::string, TopicInfo>& topics,
                     const std::string& path,
                     DatasetMetadata* metadata,
                     ReadReport* report) {
  const std::string meta_topic = metadata->topics.metadata;
  bool have_extrinsics = false;
  const auto it = topics.find(meta_topic);
  if (it != topics.end() && it->second.datatype == kStringType) {
    source.Visit({meta_topic}, [&](const std::string&, const auto& mi) {
      if (auto s = mi.template instantiate<std_msgs::String>()) {
        have_extrinsics = MetadataFromYaml(s->data, path + ":" + meta_topic, metadata);
        report->extrinsics_source = meta_topic;
      }
      return false;
    });
  }
  const auto first_frame = [&](const std::string& topic, std::string* frame) {
    if (topic.empty()) return;
    source.Visit({topic}, [&](const std::string&, const auto& mi) {
      if (auto c = mi.template instantiate<sensor_msgs::PointCloud2>()) *frame = c->header.frame_id;
      if (auto i = mi.template instantiate<sensor_msgs::Imu>()) *frame = i->header.frame_id;
      if (auto g = mi.template instantiate<sensor_msgs::NavSatFix>()) *frame = g->header.frame_id;
      return false;
    });
    if (!frame->empty() && (*frame)[0] == '/') *frame = frame->substr(1);
  };
  first_frame(report->lidar_topic, &metadata->frames.lidar);
  first_frame(report->imu_topic, &metadata->frames.imu);
  first_frame(report->gnss_topic, &metadata->frames.gnss);
  if (!have_extrinsics && topics.count("/tf_static")) {
    std::vector<geometry_msgs::TransformStamped> transforms;
    source.Visit({"/tf_static"}, [&](const std::string&, const auto& mi) {
      if (auto tf = mi.template instantiate<tf2_msgs::TFMessage>()) {
        transforms.insert(transforms.end(), tf->transforms.begin(), tf->transforms.end());
      }
      return true;
    });
    if (ExtrinsicsFromTf(transforms, metadata)) {
      CheckExtrinsics(metadata->extrinsics, path + ": /tf_static");
      have_extrinsics = true;
      report->extrinsics_source = "/tf_static";
    }
  }
  return have_extrinsics;
}

// The exact stamps of the streams a `glio record` recording carries, by topic.
template <class Source>
std::map<std::string, ExactStamps> ReadExactStamps(Source& source,
                                                   const std::map<std::string, TopicInfo>& topics) {
  std::map<std::string, ExactStamps> exact;
  const auto it = topics.find(kExactStampsTopic);
  if (it == topics.end() || it->second.datatype != kFloat64ArrayType) return exact;
  source.Visit({kExactStampsTopic}, [&](const std::string&, const auto& mi) {
    auto msg = mi.template instantiate<std_msgs::Float64MultiArray>();
    if (msg && msg->layout.dim.size() == 1) exact[msg->layout.dim[0].label].stamps = msg->data;
    return true;
  });
  return exact;
}

// A ROS recording as the Format of ReadInPhases (dataset_internal.h).
template <class Source>
class RosRecording {
 public:
  RosRecording(Source* source, const std::string& path, const ReadOptions& options)
      : source_(*source), path_(path), options_(options) {}

  void Open(ReadReport*) { topics_ = source_.Topics(); }
  bool ReadMetadata(DatasetMetadata* metadata, ReadReport* report) {
    ChooseTopics(topics_, options_, path_, metadata, report);
    return ReadRosMetadata(source_, topics_, path_, metadata, report);
  }
  std::string MissingExtrinsics(const ReadReport& report) const {
    return fmt::format("no extrinsics in the {}", ToString(report.format));
  }
  // The sensor stream and the truth, in time order.
  void Stream(const DatasetMetadata&,
              double period_s,
              const MessageSink& sink,
              reports::Trajectory* truth,
              ReadReport* report);
  std::string NoScansError(const ReadReport& report) const {
    return fmt::format("{}: LiDAR topic {} has no usable scans", path_, report.lidar_topic);
  }

 private:
  Source& source_;
  std::string path_;
  const ReadOptions& options_;
  std::map<std::string, TopicInfo> topics_;
};

template <class Source>
void RosRecording<Source>::Stream(const DatasetMetadata&,
                                  double period_s,
                                  const MessageSink& sink,
                                  reports::Trajectory* truth,
                                  ReadReport* report) {
  std::map<std::string, ExactStamps> exact = ReadExactStamps(source_, topics_);
  ExactStamps& exact_lidar = exact[report->lidar_topic];
  ExactStamps& exact_imu = exact[report->imu_topic];
  ExactStamps& exact_gnss = exact[report->gnss_topic];
  ExactStamps& exact_truth = exact[report->truth_topic];
  StreamState state;
  state.scans_total = topics_.at(report->lidar_topic).count;
  std::vector<std::string> stream_topics = {report->lidar_topic};
  if (!report->imu_topic.empty()) stream_topics.push_back(report->imu_topic);
  if (!report->gnss_topic.empty()) stream_topics.push_back(report->gnss_topic);
  const bool read_truth = truth != nullptr && !report->truth_topic.empty();
  if (read_truth) stream_topics.push_back(report->truth_topic);
  source_.Visit(stream_topics, [&](const std::string& topic, const auto& mi) {
    if (topic == report->truth_topic) {
      if (auto odom = mi.template instantiate<nav_msgs::Odometry>()) {
        TruthFromRos(odom->pose.pose, exact_truth.Take(odom->header.stamp), truth);
      } else if (auto ps = mi.template instantiate<geometry_msgs::PoseStamped>()) {
        TruthFromRos(ps->pose, exact_truth.Take(ps->header.stamp), truth);
      }
      return true;
    }
    ++state.index;
    const auto where = [&] { return fmt::format("{}: {} message {}", path_, topic, state.index); };
    if (topic == report->imu_topic) {
      fusion::ImuSample s;
      auto msg = mi.template instantiate<sensor_msgs::Imu>();
      if (msg && ImuFromRos(*msg, &exact_imu, &state, report, &s)) sink(s);
    } else if (topic == report->gnss_topic) {
      fusion::GnssFix f;
      auto msg = mi.template instantiate<sensor_msgs::NavSatFix>();
      if (msg && FixFromRos(*msg, &exact_gnss, &state, where(), report, &f)) sink(f);
    } else {
      fusion::PointCloud cloud;
      auto msg = mi.template instantiate<sensor_msgs::PointCloud2>();
      if (msg &&
          CloudFromRos(*msg, &exact_lidar, &state, where(), period_s, options_, report, &cloud)) {
        sink(cloud);
      }
    }
    return true;
  });
  if (read_truth) report->num_truth = truth->size();
  report->exact_stamps = exact_lidar.used + exact_imu.used + exact_gnss.used + exact_truth.used;
}

template <class Source>
ReadReport ReadRosRecording(Source& source,
                            const std::string& path,
                            DatasetFormat format,
                            const ReadOptions& options,
                            const MessageSink& sink,
                            DatasetMetadata* metadata,
                            reports::Trajectory* truth) {
  RosRecording<Source> recording(&source, path, options);
  return ReadInPhases(recording, format, options, sink, metadata, truth);
}

}  // namespace datasets::internal
