// ROS 2 MCAP datasets: the ROS recording writer and reader (datasets/dataset_ros_write.h,
// datasets/dataset_ros_read.h) over the MCAP file of datasets/dataset_mcap_file.h, with messages
// in CDR under ros2msg schemas (datasets/dataset_mcap_cdr.h).
//
// Besides the layout of datasets/dataset.h: the MCAP Message record's `sequence` of a NavSatFix
// carries the satellites used (ROS 2 headers have no seq; other recorders put a counter there,
// which the reader caps as it does for bags); a Metadata record "glio" holds the metadata YAML.
#include <fcntl.h>
#include <fmt/format.h>
#include <ros/message_traits.h>
#include <unistd.h>

#include <cstring>
#include <memory>
#include <set>

#include "datasets/dataset_mcap_cdr.h"
#include "datasets/dataset_mcap_file.h"
#include "datasets/dataset_ros_read.h"
#include "datasets/dataset_ros_write.h"

namespace datasets::internal {
namespace {

constexpr std::size_t kChunkBytes = std::size_t{1} << 20;

// Types the reader decodes: their channels must be ROS 2 (ros2msg schema, cdr messages).
const std::set<std::string>& DecodedTypes() {
  static const std::set<std::string> kTypes = {kCloudType,  kImuType,         kFixType,
                                               kOdomType,   kPoseType,        kTfType,
                                               kStringType, kFloat64ArrayType};
  return kTypes;
}

template <class M>
std::uint32_t Sequence(const M&) {
  return 0;
}
std::uint32_t Sequence(const sensor_msgs::NavSatFix& msg) { return msg.header.seq; }

template <class M>
void ApplySequence(std::uint32_t, M*) {}
void ApplySequence(std::uint32_t sequence, sensor_msgs::NavSatFix* msg) {
  msg->header.seq = sequence;
}

mcap::Compression ChunkCompression(const WriteOptions& options) {
  if (options.zstd) return mcap::Compression::kZstd;
  return options.lz4 ? mcap::Compression::kLz4 : mcap::Compression::kNone;
}

class McapOutput {
 public:
  McapOutput(const std::string& path, const DatasetMetadata& metadata, const WriteOptions& options)
      : file_(path, ChunkCompression(options), kChunkBytes) {
    file_.AddMetadata("glio", {{"lidar_model", metadata.lidar_model},
                               {"lidar_rate_hz", fmt::format("{:.17g}", metadata.lidar_rate_hz)},
                               {"cloud_layout", ToString(metadata.cloud_layout)},
                               {"source", metadata.source},
                               {"yaml", MetadataToYaml(metadata)}});
  }

  template <class M>
  void Write(const std::string& topic, std::int64_t record_ns, const M& msg) {
    try {
      const auto ns = static_cast<std::uint64_t>(std::max<std::int64_t>(0, record_ns));
      std::vector<std::uint8_t>* out =
          file_.BeginMessage(ChannelOf<M>(topic), Sequence(msg), ns, ns);
      mcap::EncodeCdr(msg, out);
      file_.EndMessage();
    } catch (const glio::InputError&) {
      failed_ = true;
      throw;
    }
  }

  void Close() {
    try {
      file_.Close();
    } catch (const glio::InputError&) {
      failed_ = true;
      throw;
    }
  }

  bool failed() const { return failed_; }

 private:
  template <class M>
  std::uint16_t ChannelOf(const std::string& topic) {
    const auto it = channels_.find(topic);
    if (it != channels_.end()) return it->second;
    const std::string type = ros::message_traits::DataType<M>::value();
    auto schema = schemas_.find(type);
    if (schema == schemas_.end()) {
      const std::uint16_t id =
          file_.AddSchema(mcap::Ros2TypeName(type), "ros2msg", mcap::Ros2MsgSchema(type));
      schema = schemas_.emplace(type, id).first;
    }
    return channels_[topic] = file_.AddChannel(schema->second, topic, "cdr");
  }

  mcap::FileWriter file_;
  std::map<std::string, std::uint16_t> schemas_, channels_;
  bool failed_ = false;
};

// One message of the file, converted on request as rosbag::MessageInstance converts.
class McapMessage {
 public:
  McapMessage(const mcap::MessageView& view, const std::string& type, const std::string& path)
      : view_(view), type_(type), path_(path) {}

  template <class M>
  std::shared_ptr<M> instantiate() const {
    if (type_ != ros::message_traits::DataType<M>::value()) return nullptr;
    auto msg = std::make_shared<M>();
    const std::string where = fmt::format("{}: offset {}: {} message at log time {} ns", path_,
                                          view_.offset, view_.channel->topic, view_.log_time_ns);
    mcap::DecodeCdr(view_.data, view_.size, where, msg.get());
    ApplySequence(view_.sequence, msg.get());
    return msg;
  }

 private:
  const mcap::MessageView& view_;
  const std::string& type_;
  const std::string& path_;
};

// An MCAP file as the Source of ReadRosRecording.
class McapSource {
 public:
  explicit McapSource(const std::string& path) : path_(path), file_(path) {
    for (const auto& [id, channel] : file_.channels()) types_[id] = CheckedType(channel);
  }

  std::map<std::string, TopicInfo> Topics() const {
    std::map<std::string, TopicInfo> topics;
    for (const auto& [id, channel] : file_.channels()) {
      TopicInfo& info = topics[channel.topic];
      info.datatype = types_.at(id);
      info.count += static_cast<std::size_t>(file_.MessageCount(id));
    }
    return topics;
  }

  template <class Fn>
  void Visit(const std::vector<std::string>& topics, Fn&& fn) {
    std::vector<std::uint16_t> ids;
    for (const auto& [id, channel] : file_.channels()) {
      if (std::find(topics.begin(), topics.end(), channel.topic) != topics.end()) ids.push_back(id);
    }
    file_.ForEachMessage(ids, [&](const mcap::MessageView& view) {
      return fn(view.channel->topic, McapMessage(view, types_.at(view.channel->id), path_));
    });
  }

 private:
  // The channel's type as "pkg/Type"; glio::InputError when a type the reader decodes is not ROS 2.
  std::string CheckedType(const mcap::Channel& channel) const {
    const auto it = file_.schemas().find(channel.schema_id);
    if (it == file_.schemas().end()) {
      if (channel.schema_id == 0) return "(no schema)";
      throw glio::InputError(fmt::format("{}: Channel {} ({}): schema {} is not in the summary",
                                         path_, channel.id, channel.topic, channel.schema_id));
    }
    const mcap::Schema& schema = it->second;
    const std::string type = mcap::RosTypeName(schema.name);
    if (!DecodedTypes().count(type)) return type;
    if (schema.encoding != "ros2msg" && schema.encoding != "ros2idl") {
      throw glio::InputError(fmt::format(
          "{}: Schema {} '{}' (channel {}) has encoding '{}': expected 'ros2msg' or 'ros2idl' "
          "(a ROS 2 schema)",
          path_, schema.id, schema.name, channel.topic, schema.encoding));
    }
    if (channel.message_encoding != "cdr") {
      throw glio::InputError(
          fmt::format("{}: Channel {} ({}) has message encoding '{}': expected 'cdr' (ROS 2)",
                      path_, channel.id, channel.topic, channel.message_encoding));
    }
    return type;
  }

  std::string path_;
  mcap::FileReader file_;
  std::map<std::uint16_t, std::string> types_;
};

}  // namespace

bool HasMcapMagic(const std::string& path) {
  std::uint8_t head[sizeof(mcap::kMagic)] = {};
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return false;
  const ssize_t n = ::read(fd, head, sizeof(head));
  ::close(fd);
  return n == static_cast<ssize_t>(sizeof(head)) &&
         std::memcmp(head, mcap::kMagic, sizeof(head)) == 0;
}

std::unique_ptr<FormatWriter> OpenMcapWriter(const std::string& path,
                                             const DatasetMetadata& metadata,
                                             const WriteOptions& options) {
  return std::make_unique<RosWriter<McapOutput>>(path, metadata, path, metadata, options);
}

ReadReport ReadMcap(const std::string& path,
                    const ReadOptions& options,
                    const MessageSink& sink,
                    DatasetMetadata* metadata,
                    reports::Trajectory* truth) {
  try {
    McapSource source(path);
    return ReadRosRecording(source, path, DatasetFormat::kMcap, options, sink, metadata, truth);
  } catch (const std::bad_alloc&) {
    throw glio::InputError(fmt::format("{}: corrupt record sizes: truncated MCAP file?", path));
  }
}

}  // namespace datasets::internal
