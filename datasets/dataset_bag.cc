// ROS1 bag writer (librosbag_storage, no roscore): the writing of datasets/dataset_ros_write.h
// into a rosbag::Bag. Layout: datasets/dataset.h.
#include <rosbag/bag.h>
#include <rosbag/exceptions.h>

#include <cstdio>
#include <memory>

#include "datasets/dataset_ros_write.h"

namespace datasets::internal {
namespace {

class BagOutput {
 public:
  BagOutput(const std::string& path, const WriteOptions& options) : path_(path) {
    try {
      bag_->open(path, rosbag::bagmode::Write);
      bag_->setCompression(options.lz4 ? rosbag::compression::LZ4
                                       : rosbag::compression::Uncompressed);
    } catch (const rosbag::BagException& e) {
      throw glio::InputError(fmt::format("{}: cannot create bag: {}", path, FirstLine(e.what())));
    }
  }
  BagOutput(const BagOutput&) = delete;
  BagOutput& operator=(const BagOutput&) = delete;

  // A bag that failed to write (disk full, I/O error) cannot be closed: rosbag::Bag's destructor
  // would write the index again, throw BagIOException from a destructor and abort the process.
  // The Bag object is dropped without its destructor (its file handle is reclaimed at exit) and
  // the partial file is removed, so no half-written bag is left behind.
  ~BagOutput() {
    if (failed_) {
      (void)bag_.release();
      std::remove(path_.c_str());
    }
  }

  template <class M>
  void Write(const std::string& topic, std::int64_t record_ns, const M& msg) {
    try {
      bag_->write(topic, RosTimeFromNs(record_ns), msg);
    } catch (const rosbag::BagException& e) {
      Fail(e);
    }
  }

  void Close() {
    try {
      bag_->close();
    } catch (const rosbag::BagException& e) {
      Fail(e);
    }
  }

  bool failed() const { return failed_; }

 private:
  [[noreturn]] void Fail(const rosbag::BagException& e) {
    failed_ = true;
    throw glio::InputError(fmt::format("{}: write failed: {}", path_, FirstLine(e.what())));
  }

  std::string path_;
  // Owned; released without deleting after a failed write (see ~BagOutput).
  std::unique_ptr<rosbag::Bag> bag_ = std::make_unique<rosbag::Bag>();
  bool failed_ = false;
};

}  // namespace

std::unique_ptr<FormatWriter> OpenBagWriter(const std::string& path,
                                            const DatasetMetadata& metadata,
                                            const WriteOptions& options) {
  return std::make_unique<RosWriter<BagOutput>>(path, metadata, path, options);
}

}  // namespace datasets::internal
