// ROS1 bag reader: rosbag_storage underneath, the reading of datasets/dataset_ros_read.h on top
// (topics by type, the drivers' point layouts, repairs counted, record-time order).
#include <fmt/format.h>
#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <rosbag/view.h>

#include <map>

#include "datasets/dataset_internal.h"
#include "datasets/dataset_ros_read.h"

namespace datasets::internal {
namespace {

// A bag as the Source of ReadRosRecording.
class BagSource {
 public:
  explicit BagSource(rosbag::Bag* bag) : bag_(bag) {}

  std::map<std::string, TopicInfo> Topics() {
    std::map<std::string, TopicInfo> topics;
    rosbag::View all(*bag_);
    for (const rosbag::ConnectionInfo* c : all.getConnections()) {
      topics[c->topic].datatype = c->datatype;
    }
    for (auto& [name, info] : topics)
      info.count = rosbag::View(*bag_, rosbag::TopicQuery(name)).size();
    return topics;
  }

  template <class Fn>
  void Visit(const std::vector<std::string>& topics, Fn&& fn) {
    rosbag::View view(*bag_, rosbag::TopicQuery(topics));
    for (const rosbag::MessageInstance& mi : view) {
      if (!fn(mi.getTopic(), mi)) break;
    }
  }

 private:
  rosbag::Bag* bag_;
};

template <class Fn>
void Guarded(const std::string& path, Fn&& fn) {
  try {
    fn();
  } catch (const glio::InputError&) {
    throw;
  } catch (const rosbag::BagException& e) {
    throw glio::InputError(
        fmt::format("{}: unreadable bag ({}): truncated or unindexed? try `rosbag reindex`", path,
                    FirstLine(e.what())));
  } catch (const ros::Exception& e) {
    throw glio::InputError(
        fmt::format("{}: corrupt message data ({}): truncated bag?", path, FirstLine(e.what())));
  } catch (const std::bad_alloc&) {
    throw glio::InputError(fmt::format("{}: corrupt record sizes: truncated bag?", path));
  }
}

}  // namespace

ReadReport ReadBag(const std::string& path,
                   const ReadOptions& options,
                   const MessageSink& sink,
                   DatasetMetadata* metadata,
                   reports::Trajectory* truth) {
  rosbag::Bag bag;
  Guarded(path, [&] { bag.open(path, rosbag::bagmode::Read); });
  BagSource source(&bag);
  ReadReport report;
  Guarded(path, [&] {
    report = ReadRosRecording(source, path, DatasetFormat::kBag, options, sink, metadata, truth);
  });
  return report;
}

}  // namespace datasets::internal
