// ROS1 bag reader: rosbag_storage underneath, the reading of datasets/dataset_ros_read.h on top
// (topics by type, the drivers' point layouts, repairs counted, record-time order).
#include <fmt/format.h>
#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <rosbag/view.h>

#include <cstdint>
#include <fstream>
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

// The record lengths of a version 2.0 bag checked against the file before rosbag reads it
// (ROS wiki, Bags/Format/2.0: after the "#ROSBAG V2.0" line, records of <header_len><header>
// <data_len><data>, lengths little-endian uint32; a header is fields <field_len><name>=<value>).
// rosbag sizes its buffer by a length before it reads the bytes, so a corrupt length of gigabytes
// was an allocation of gigabytes before the read failed (a std::bad_alloc only where memory is not
// overcommitted). The top-level records are walked, and the records inside an uncompressed chunk
// within the chunk: a seek per record. Other versions are left to rosbag, which names the
// version it cannot read; a compressed chunk's records to the decompressor's own bounds.
class BagRecordCheck {
 public:
  explicit BagRecordCheck(const std::string& path)
      : path_(path), in_(path, std::ios::binary | std::ios::ate) {}

  void Run() {
    if (!in_) return;  // rosbag reports the missing or unreadable file
    size_ = static_cast<std::uint64_t>(in_.tellg());
    static constexpr char kMagic[] = "#ROSBAG V2.0\n";
    const std::uint64_t start = sizeof(kMagic) - 1;
    std::string magic(start, '\0');
    in_.seekg(0);
    if (!in_.read(magic.data(), static_cast<std::streamsize>(start)) || magic != kMagic) return;
    Walk(start, size_, true);
  }

 private:
  // The records in [at, end); inside a chunk when !top.
  void Walk(std::uint64_t at, std::uint64_t end, bool top) {
    // Fewer than 4 bytes left for a length sizes nothing: rosbag reports the truncation itself
    // where it reads there, and ignores trailing bytes past the records its index names.
    while (at + 4 <= end) {
      const std::uint64_t header_len = Length(at, end, "header length");
      const std::uint64_t data_at = at + 4 + header_len;
      if (data_at + 4 > end) return;
      const std::uint64_t data_len = Length(data_at, end, "data length");
      if (top && IsUncompressedChunk(at + 4, header_len))
        Walk(data_at + 4, data_at + 4 + data_len, false);
      at = data_at + 4 + data_len;
    }
  }

  // The length at `at` (at + 4 <= end), at most the bytes left before `end`.
  std::uint64_t Length(std::uint64_t at, std::uint64_t end, const char* what) {
    const std::uint64_t n = U32(at);
    if (n > end - at - 4) {
      throw glio::InputError(fmt::format(
          "{}: the record at byte {} has a {} of {} bytes, past the end of its {} at byte {}: "
          "truncated or corrupt bag?",
          path_, at, what, n, end == size_ ? "file" : "chunk", end));
    }
    return n;
  }

  std::uint64_t U32(std::uint64_t at) {
    unsigned char b[4] = {0, 0, 0, 0};
    in_.seekg(static_cast<std::streamoff>(at));
    in_.read(reinterpret_cast<char*>(b), 4);
    if (!in_) throw glio::InputError(fmt::format("{}: unreadable at byte {}", path_, at));
    return b[0] | (b[1] << 8) | (b[2] << 16) | (std::uint64_t{b[3]} << 24);
  }

  // A chunk record (op 0x05) whose compression is "none".
  bool IsUncompressedChunk(std::uint64_t at, std::uint64_t header_len) {
    std::string header(header_len, '\0');
    in_.seekg(static_cast<std::streamoff>(at));
    if (!in_.read(header.data(), static_cast<std::streamsize>(header_len))) return false;
    bool chunk = false, none = false;
    for (std::size_t i = 0; i + 4 <= header.size();) {
      const auto* b = reinterpret_cast<const unsigned char*>(header.data() + i);
      const std::uint64_t n = b[0] | (b[1] << 8) | (b[2] << 16) | (std::uint64_t{b[3]} << 24);
      if (n > header.size() - i - 4) return false;  // rosbag rejects the header itself
      const std::string field = header.substr(i + 4, n);
      chunk = chunk || field == std::string("op=\x05", 4);
      none = none || field == "compression=none";
      i += 4 + n;
    }
    return chunk && none;
  }

  std::string path_;
  std::ifstream in_;
  std::uint64_t size_ = 0;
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
  BagRecordCheck(path).Run();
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
