// The structure of a version 2.0 bag checked before rosbag_storage reads it (declared in
// datasets/dataset_internal.h, CheckBagStructure).
//
// rosbag trusts the file's lengths and offsets: it sizes a buffer by a record's header length
// before it reads the bytes (a corrupt length of gigabytes was an allocation of gigabytes),
// ros::Header::parse reads a field by its own length past the end of its header (a heap
// over-read), and a message is read at the offset an index record names inside the chunk's
// buffer with no bound at all (a heap use-after-free in Bag::readMessageDataHeaderFromBuffer).
// All three were found by tests/fuzz/fuzz_bag.cc. So every byte range rosbag will parse is
// checked here first, and a bag that breaks the format is a one-line error naming the file and
// the byte.
//
// The format (ROS wiki, Bags/Format/2.0): the line "#ROSBAG V2.0", then records of
// <header_len:u32><header><data_len:u32><data>, little-endian; a header is fields
// <field_len:u32><name>=<value> with a one-byte `op` among them. The first record is the bag
// header (op 0x03: index_pos, conn_count, chunk_count); chunks (0x05: compression, size) hold
// connection (0x07) and message data (0x02) records, each chunk followed by its index data
// records (0x04: one 12-byte entry per message, the offset of its record in the uncompressed
// chunk); at index_pos the connection records and the chunk info records (0x06: chunk_pos) close
// the file.
#include <bzlib.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "common/input_error.h"
#include "datasets/dataset_internal.h"
#include "datasets/dataset_mcap_records.h"

namespace datasets::internal {
namespace {

constexpr std::uint8_t kOpMessageDefinition = 0x01;  // version 1.2's; rosbag still skips it
constexpr std::uint8_t kOpMessageData = 0x02;
constexpr std::uint8_t kOpBagHeader = 0x03;
constexpr std::uint8_t kOpIndexData = 0x04;
constexpr std::uint8_t kOpChunk = 0x05;
constexpr std::uint8_t kOpChunkInfo = 0x06;
constexpr std::uint8_t kOpConnection = 0x07;

// The MCAP reader's bounds on a chunk (datasets/dataset_mcap_file_reader.cc): at most 1 GiB
// uncompressed and 1024 times its compressed bytes (plus 1 MiB), so that a corrupt size cannot
// ask for more memory than the file could honestly expand to.
constexpr std::uint64_t kMaxChunkBytes = std::uint64_t{1} << 30;
// ros::Header::parse (cpp_common, header.cpp) refuses a field longer than this, and logs it.
constexpr std::uint64_t kMaxFieldBytes = 1000000;

std::uint64_t LittleEndian(const char* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(p[i]);
  return v;
}

// Bytes by position: the file, or a chunk's uncompressed records in memory.
class Bytes {
 public:
  virtual ~Bytes() = default;
  virtual std::uint64_t size() const = 0;
  // n bytes at `at` (at + n <= size()).
  virtual std::string Read(std::uint64_t at, std::uint64_t n) = 0;
};

// The file by pread: exactly the bytes asked for (a buffered stream refilled its whole buffer
// after every seek, 8 KiB for each 4-byte length).
class FileBytes : public Bytes {
 public:
  FileBytes(const std::string& path, int fd, std::uint64_t size)
      : path_(path), fd_(fd), size_(size) {}
  std::uint64_t size() const override { return size_; }
  std::string Read(std::uint64_t at, std::uint64_t n) override {
    std::string out;
    ReadInto(at, n, &out);
    return out;
  }
  // Into `out`, whose memory is reused from call to call.
  void ReadInto(std::uint64_t at, std::uint64_t n, std::string* out) {
    out->resize(n);
    for (std::uint64_t done = 0; done < n;) {
      const ssize_t got = ::pread(fd_, out->data() + done, n - done, static_cast<off_t>(at + done));
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) throw glio::InputError(fmt::format("{}: unreadable at byte {}", path_, at));
      done += static_cast<std::uint64_t>(got);
    }
  }

 private:
  const std::string& path_;
  int fd_;
  std::uint64_t size_;
};

class MemoryBytes : public Bytes {
 public:
  MemoryBytes(const void* data, std::uint64_t size)
      : data_(static_cast<const char*>(data)), size_(size) {}
  std::uint64_t size() const override { return size_; }
  std::string Read(std::uint64_t at, std::uint64_t n) override {
    return std::string(data_ + at, n);
  }

 private:
  const char* data_;
  std::uint64_t size_;
};

struct Record {
  std::uint64_t at = 0;  // of its header length
  std::uint8_t op = 0;
  std::map<std::string, std::string> fields;
  std::uint64_t data_at = 0;
  std::uint64_t data_len = 0;
  std::uint64_t end() const { return data_at + data_len; }
};

class BagStructureCheck {
 public:
  explicit BagStructureCheck(const std::string& path) : path_(path) {}

  void Run() {
    struct Fd {
      int fd;
      ~Fd() {
        if (fd >= 0) ::close(fd);
      }
    } const opened{::open(path_.c_str(), O_RDONLY | O_CLOEXEC)};
    struct stat st {};
    // A missing, unreadable or special file: rosbag names it.
    if (opened.fd < 0 || ::fstat(opened.fd, &st) != 0 || !S_ISREG(st.st_mode)) return;
    FileBytes file(path_, opened.fd, static_cast<std::uint64_t>(st.st_size));
    const std::uint64_t size = file.size();
    static constexpr char kMagic[] = "#ROSBAG V2.0\n";
    constexpr std::uint64_t kStart = sizeof(kMagic) - 1;
    if (size < kStart || file.Read(0, kStart) != kMagic) {
      const std::string first = size == 0 ? "" : file.Read(0, std::min<std::uint64_t>(size, 16));
      throw glio::InputError(fmt::format(
          "{}: not a version 2.0 ROS bag (it starts with '{}', expected '#ROSBAG V2.0'){}", path_,
          glio::OneLine(first.substr(0, first.find('\n')), 40),
          first.rfind("#ROSBAG V1.", 0) == 0 ? ": rewrite it with `rosbag fix`" : ""));
    }
    std::set<std::uint64_t> starts;
    std::map<std::uint64_t, std::vector<std::uint64_t>> chunk_message_starts;  // by chunk record
    const std::vector<std::uint64_t>* last_chunk = nullptr;
    std::vector<std::uint64_t> chunk_positions;
    std::uint64_t index_pos = 0;
    bool first = true;
    Walk(file, kStart, "file", [&](const Record& r) {
      starts.insert(r.at);
      if (first) {
        first = false;
        if (r.op != kOpBagHeader) Fail(r, "is not the bag header (op 0x03)");
        index_pos = Field(r, "index_pos", 8);
        Field(r, "conn_count", 4);
        Field(r, "chunk_count", 4);
        return;
      }
      switch (r.op) {
        case kOpChunk:
          last_chunk = &(chunk_message_starts[r.at] = CheckChunk(file, r));
          break;
        case kOpIndexData: {
          const std::uint64_t count = Field(r, "count", 4);
          Field(r, "conn", 4);
          if (Field(r, "ver", 4) != 1) Fail(r, "has an index version other than 1");
          if (r.data_len != 12 * count) {
            Fail(r, fmt::format("has {} data bytes for {} index entries of 12", r.data_len, count));
          }
          if (last_chunk == nullptr) Fail(r, "indexes messages before any chunk");
          const std::string entries = file.Read(r.data_at, r.data_len);
          for (std::uint64_t i = 0; i < count; ++i) {
            const std::uint64_t offset = LittleEndian(entries.data() + 12 * i + 8, 4);
            if (!std::binary_search(last_chunk->begin(), last_chunk->end(), offset)) {
              Fail(r, fmt::format("has index entry {} at chunk offset {}, where its chunk has no "
                                  "message record",
                                  i, offset));
            }
          }
          break;
        }
        case kOpChunkInfo: {
          const std::uint64_t count = Field(r, "count", 4);
          if (Field(r, "ver", 4) != 1) Fail(r, "has a chunk info version other than 1");
          Field(r, "start_time", 8);
          Field(r, "end_time", 8);
          chunk_positions.push_back(Field(r, "chunk_pos", 8));
          if (r.data_len != 8 * count) {
            Fail(r,
                 fmt::format("has {} data bytes for {} connection counts of 8", r.data_len, count));
          }
          break;
        }
        case kOpConnection:
          CheckConnection(file, r);
          break;
        default:
          break;  // rosbag reads records by index_pos and chunk_pos only, and checks each op
      }
    });
    if (index_pos == 0) {
      throw glio::InputError(
          fmt::format("{}: unindexed bag (its index position is 0): try `rosbag reindex`", path_));
    }
    if (starts.count(index_pos) == 0) {
      throw glio::InputError(fmt::format(
          "{}: the bag header's index position {} is not the start of a record: corrupt bag?",
          path_, index_pos));
    }
    for (std::uint64_t pos : chunk_positions) {
      if (chunk_message_starts.count(pos) == 0) {
        throw glio::InputError(fmt::format(
            "{}: a chunk info names a chunk at byte {}, where no chunk record starts: corrupt "
            "bag?",
            path_, pos));
      }
    }
  }

 private:
  [[noreturn]] void Fail(const Record& r, const std::string& what) const {
    throw glio::InputError(
        fmt::format("{}: the record at byte {}{} {}: corrupt bag?", path_, r.at, where_, what));
  }

  // The value of a header field of exactly `bytes` bytes (little-endian), as rosbag's readField
  // requires it.
  std::uint64_t Field(const Record& r, const std::string& name, int bytes) const {
    const auto it = r.fields.find(name);
    if (it == r.fields.end() || it->second.size() != static_cast<std::size_t>(bytes)) {
      Fail(r, fmt::format("has no {}-byte field '{}'", bytes, name));
    }
    return LittleEndian(it->second.data(), bytes);
  }

  // The fields of a header (or of a connection's data, also a header): each <len><name=value>
  // inside it, as ros::Header::parse reads them.
  std::map<std::string, std::string> Fields(const std::string& header,
                                            std::uint64_t at,
                                            const char* what) const {
    std::map<std::string, std::string> fields;
    for (std::size_t i = 0; i < header.size();) {
      const std::uint64_t n =
          header.size() - i < 4 ? header.size() : LittleEndian(header.data() + i, 4);
      if (n > header.size() - std::min<std::size_t>(header.size(), i + 4)) {
        throw glio::InputError(fmt::format(
            "{}: the {} at byte {}{} has a field at its byte {} that runs past its {} bytes: "
            "corrupt bag?",
            path_, what, at, where_, i, header.size()));
      }
      if (n > kMaxFieldBytes) {
        throw glio::InputError(fmt::format(
            "{}: the {} at byte {}{} has a field of {} bytes at its byte {}: expected at most "
            "{} (ROS's header parser refuses longer ones)",
            path_, what, at, where_, n, i, kMaxFieldBytes));
      }
      const std::string field = header.substr(i + 4, n);
      const std::size_t eq = field.find('=');
      if (eq != std::string::npos) fields.emplace(field.substr(0, eq), field.substr(eq + 1));
      i += 4 + n;
    }
    return fields;
  }

  // The records in bytes [begin, end of bytes), in order: every length within the bytes, every
  // header's fields within the header, an op in each.
  template <class Fn>
  void Walk(Bytes& bytes, std::uint64_t begin, const char* container, Fn&& fn) {
    const std::uint64_t end = bytes.size();
    for (std::uint64_t at = begin; at < end;) {
      const auto length = [&](std::uint64_t pos, const char* what) {
        const std::uint64_t n = end - pos < 4 ? end : LittleEndian(bytes.Read(pos, 4).data(), 4);
        if (end - pos < 4 || n > end - pos - 4) {
          throw glio::InputError(
              fmt::format("{}: the record at byte {}{} has a {} past the end of its {} at byte {}: "
                          "truncated or corrupt bag? try `rosbag reindex`",
                          path_, at, where_, what, container, end));
        }
        return n;
      };
      Record r;
      r.at = at;
      const std::uint64_t header_len = length(at, "header length");
      r.fields = Fields(bytes.Read(at + 4, header_len), at, "record");
      r.data_len = length(at + 4 + header_len, "data length");
      r.data_at = at + 8 + header_len;
      const auto op = r.fields.find("op");
      if (op == r.fields.end() || op->second.size() != 1) Fail(r, "has no one-byte field 'op'");
      r.op = static_cast<std::uint8_t>(op->second[0]);
      fn(r);
      at = r.end();
    }
  }

  void CheckConnection(Bytes& bytes, const Record& r) const {
    Field(r, "conn", 4);
    if (r.fields.count("topic") == 0) Fail(r, "is a connection without a 'topic'");
    Fields(bytes.Read(r.data_at, r.data_len), r.at, "connection record");
  }

  // A chunk's records, uncompressed, walked inside it; returns the offsets (ascending) of those
  // where a message read (rosbag: records of op 0x01 or 0x07 skipped to a 0x02) stays inside the
  // chunk.
  std::vector<std::uint64_t> CheckChunk(FileBytes& file, const Record& chunk) {
    const auto it = chunk.fields.find("compression");
    if (it == chunk.fields.end()) Fail(chunk, "is a chunk without a 'compression'");
    const std::string compression = it->second;
    const std::uint64_t size = Field(chunk, "size", 4);
    if (compression == "none" && size != chunk.data_len) {
      Fail(chunk,
           fmt::format("is an uncompressed chunk of {} bytes that says {}", chunk.data_len, size));
    }
    if (compression != "none" && compression != "bz2" && compression != "lz4") {
      Fail(chunk, fmt::format("has compression '{}', expected none, bz2 or lz4",
                              glio::OneLine(compression, 40)));
    }
    if (size > kMaxChunkBytes || size > 1024 * chunk.data_len + (1u << 20)) {
      Fail(chunk, fmt::format("says {} bytes uncompressed for {} compressed: expected at most "
                              "1 GiB and 1024x",
                              size, chunk.data_len));
    }
    // One read of the chunk (a read per record cost more in system calls than the copy), into
    // buffers kept from chunk to chunk, so that only their growth is zero-filled.
    std::vector<std::uint8_t>& records = records_;
    std::string& compressed = compressed_;
    file.ReadInto(chunk.data_at, chunk.data_len, &compressed);
    if (compression != "none") {
      records.resize(size);
      std::string error;
      if (compression == "lz4") {  // roslz4 writes LZ4 frames
        error = mcap::Decompress("lz4", reinterpret_cast<const std::uint8_t*>(compressed.data()),
                                 compressed.size(), records.size(), &records);
      } else {
        auto n = static_cast<unsigned>(size);
        const int rc = BZ2_bzBuffToBuffDecompress(reinterpret_cast<char*>(records.data()), &n,
                                                  compressed.data(),
                                                  static_cast<unsigned>(compressed.size()), 0, 0);
        if (rc != BZ_OK) error = fmt::format("bz2 error {}", rc);
        if (rc == BZ_OK && n != size) error = "bz2 output shorter than declared";
      }
      if (!error.empty()) Fail(chunk, fmt::format("does not decompress ({})", error));
    }
    MemoryBytes inside = compression == "none" ? MemoryBytes(compressed.data(), compressed.size())
                                               : MemoryBytes(records.data(), records.size());
    std::vector<std::uint8_t> ops;
    std::vector<std::uint64_t> starts;
    where_ = fmt::format(" of the chunk at byte {}", chunk.at);
    Walk(inside, 0, "chunk", [&](const Record& r) {
      if (r.op == kOpConnection) CheckConnection(inside, r);
      starts.push_back(r.at);
      ops.push_back(r.op);
    });
    where_.clear();
    std::vector<bool> reaches(starts.size(), false);
    bool reaches_message = false;  // from the record after this one
    for (std::size_t i = starts.size(); i-- > 0;) {
      if (ops[i] == kOpMessageData) {
        reaches_message = true;
      } else if (ops[i] != kOpMessageDefinition && ops[i] != kOpConnection) {
        reaches_message = true;  // rosbag stops there with its own error
      }
      reaches[i] = reaches_message;
    }
    std::vector<std::uint64_t> message_starts;
    for (std::size_t i = 0; i < starts.size(); ++i) {
      if (reaches[i]) message_starts.push_back(starts[i]);
    }
    return message_starts;
  }

  const std::string& path_;
  std::string where_;  // " of the chunk at byte N" while inside a chunk
  std::vector<std::uint8_t> records_;
  std::string compressed_;
};

}  // namespace

void CheckBagStructure(const std::string& path) { BagStructureCheck(path).Run(); }

}  // namespace datasets::internal
