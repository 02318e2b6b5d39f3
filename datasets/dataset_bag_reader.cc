// ROS1 bag reader: rosbag_storage underneath, the reading of datasets/dataset_ros_read.h on top
// (topics by type, the drivers' point layouts, repairs counted, record-time order).
#include <fmt/format.h>
#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <rosbag/view.h>

#include <map>
#include <memory>

#include "datasets/dataset_internal.h"
#include "datasets/dataset_mcap_cdr.h"
#include "datasets/dataset_ros_read.h"

namespace datasets::internal {
namespace {

// One message of the bag, converted on request as rosbag::MessageInstance::instantiate converts
// (a null pointer for another type, by its MD5 sum), but decoded by DecodeRos1 from the record's
// bytes: roscpp's deserializer sizes a vector by the count the data declares before it reads it.
class BagMessage {
 public:
  BagMessage(const rosbag::MessageInstance& mi, const std::string& path) : mi_(mi), path_(path) {}

  template <class M>
  std::shared_ptr<M> instantiate() const {
    if (!mi_.isType<M>()) return nullptr;
    const std::uint32_t size = mi_.size();
    const std::unique_ptr<std::uint8_t[]> bytes(new std::uint8_t[size]);  // filled by write
    ros::serialization::OStream stream(bytes.get(), size);
    mi_.write(stream);
    auto msg = std::make_shared<M>();
    const std::string where = fmt::format("{}: {} message at record time {}.{:09d} s", path_,
                                          mi_.getTopic(), mi_.getTime().sec, mi_.getTime().nsec);
    DecodeRos1(bytes.get(), size, where, msg.get());
    return msg;
  }

 private:
  const rosbag::MessageInstance& mi_;
  const std::string& path_;
};

// A bag as the Source of ReadRosRecording.
class BagSource {
 public:
  BagSource(rosbag::Bag* bag, const std::string& path) : bag_(bag), path_(path) {}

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
      if (!fn(mi.getTopic(), BagMessage(mi, path_))) break;
    }
  }

 private:
  rosbag::Bag* bag_;
  const std::string& path_;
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
  CheckBagStructure(path);
  rosbag::Bag bag;
  Guarded(path, [&] { bag.open(path, rosbag::bagmode::Read); });
  BagSource source(&bag, path);
  ReadReport report;
  Guarded(path, [&] {
    report = ReadRosRecording(source, path, DatasetFormat::kBag, options, sink, metadata, truth);
  });
  return report;
}

}  // namespace datasets::internal
