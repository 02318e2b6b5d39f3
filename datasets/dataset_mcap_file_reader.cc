// MCAP reader: magics, footer, CRC-checked summary, then one CRC-checked chunk at a time.
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "datasets/dataset.h"
#include "datasets/dataset_mcap_file.h"

namespace datasets::internal::mcap {
namespace {

// A chunk may not claim more than this after decompression (a corrupt size must not allocate
// gigabytes): 1 GiB, and at most 1024 times its compressed size plus 1 MiB.
constexpr std::uint64_t kMaxChunkBytes = std::uint64_t{1} << 30;

std::string MagicText() { return "89 4D 43 41 50 30 0D 0A (\\x89MCAP0\\r\\n)"; }

}  // namespace

FileReader::FileReader(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDONLY);
  try {
    Open();
  } catch (...) {  // the destructor does not run for a constructor that throws
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    throw;
  }
}

void FileReader::Open() {
  const std::string& path = path_;
  struct stat info {};
  if (fd_ < 0 || ::fstat(fd_, &info) != 0) {
    throw glio::InputError(
        fmt::format("{}: cannot open MCAP file: {}", path, std::strerror(errno)));
  }
  size_ = static_cast<std::uint64_t>(info.st_size);
  const std::uint64_t min_size = 2 * sizeof(kMagic) + kRecordHeaderSize + kFooterContentSize;
  if (size_ >= sizeof(kMagic) &&
      std::memcmp(ReadAt(0, sizeof(kMagic), size_, "magic"), kMagic, sizeof(kMagic)) != 0) {
    throw glio::InputError(fmt::format("{}: offset 0: bad magic: expected {}", path, MagicText()));
  }
  if (size_ < min_size) {
    throw glio::InputError(
        fmt::format("{}: truncated: {} bytes, expected at least {} (magic, footer, "
                    "magic)",
                    path, size_, min_size));
  }
  if (std::memcmp(ReadAt(size_ - 8, 8, size_, "magic"), kMagic, sizeof(kMagic)) != 0) {
    throw glio::InputError(fmt::format(
        "{}: offset {}: no closing magic: truncated or unfinished MCAP file (expected {} at the "
        "end; `mcap recover` can rebuild an unfinished recording)",
        path, size_ - 8, MagicText()));
  }
  const std::uint8_t* head = ReadAt(8, 1, size_, "Header");
  if (*head != kHeader) {
    throw glio::InputError(
        fmt::format("{}: offset 8: expected a Header record, found {}", path, OpcodeName(*head)));
  }
  const std::uint64_t footer_at = size_ - 8 - kRecordHeaderSize - kFooterContentSize;
  const std::uint8_t* f =
      ReadAt(footer_at, kRecordHeaderSize + kFooterContentSize, size_, "Footer");
  ByteReader footer(f, kRecordHeaderSize + kFooterContentSize, path_, footer_at, kFooter);
  const std::uint8_t opcode = footer.U8();
  const std::uint64_t length = footer.U64();
  if (opcode != kFooter || length != kFooterContentSize) {
    footer.Fail(
        fmt::format("expected a Footer (opcode 0x02, length 20) before the closing magic, "
                    "found opcode 0x{:02x} length {}",
                    opcode, length));
  }
  const std::uint64_t summary_start = footer.U64();
  const std::uint64_t summary_offset_start = footer.U64();
  const std::uint32_t summary_crc = footer.U32();
  if (summary_start == 0) {
    footer.Fail("no summary section: expected an indexed MCAP file (chunk indexes in the summary)");
  }
  if (summary_start < 8 || summary_start > footer_at ||
      (summary_offset_start != 0 &&
       (summary_offset_start < summary_start || summary_offset_start > footer_at))) {
    footer.Fail(fmt::format("summary offsets {} / {} are not within the file's {} bytes",
                            summary_start, summary_offset_start, size_));
  }
  data_end_ = summary_start;
  ReadSummary(summary_start, footer_at, summary_crc);
}

FileReader::~FileReader() {
  if (fd_ >= 0) ::close(fd_);
}

const std::uint8_t* FileReader::ReadAt(std::uint64_t offset,
                                       std::uint64_t size,
                                       std::uint64_t limit,
                                       const char* what) {
  if (offset > limit || size > limit - offset) {
    throw glio::InputError(
        fmt::format("{}: offset {}: {} of {} bytes runs past byte {}: truncated or "
                    "corrupt file",
                    path_, offset, what, size, limit));
  }
  buffer_.resize(static_cast<std::size_t>(size));
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n =
        ::pread(fd_, buffer_.data() + done, size - done, static_cast<off_t>(offset + done));
    if (n <= 0) {
      throw glio::InputError(fmt::format("{}: offset {}: cannot read {}: {}", path_, offset + done,
                                         what,
                                         n == 0 ? "unexpected end of file" : std::strerror(errno)));
    }
    done += static_cast<std::size_t>(n);
  }
  return buffer_.data();
}

void FileReader::ReadSummary(std::uint64_t start, std::uint64_t footer_at, std::uint32_t crc) {
  // The CRC covers the summary and its offsets and the footer up to summary_crc.
  const std::uint64_t covered = footer_at - start + kRecordHeaderSize + 16;
  const std::uint8_t* p = ReadAt(start, covered, size_, "summary");
  const std::vector<std::uint8_t> bytes(p, p + covered);
  const std::uint32_t actual = Crc32(0, bytes.data(), bytes.size());
  if (crc != 0 && crc != actual) {
    throw glio::InputError(
        fmt::format("{}: offset {}: summary CRC 0x{:08x} does not match the stored "
                    "0x{:08x}: corrupt file",
                    path_, start, actual, crc));
  }
  std::uint64_t pos = 0;
  const std::uint64_t end = footer_at - start;
  while (pos < end) {
    ByteReader head(bytes.data() + pos, end - pos, path_, start + pos, kSummaryOffset);
    const std::uint8_t opcode = head.U8();
    const std::uint64_t length = head.U64();
    if (length > head.remaining()) {
      ByteReader(nullptr, 0, path_, start + pos, opcode)
          .Fail(fmt::format("content length {} runs past the summary's end", length));
    }
    ParseSummaryRecord(opcode, start + pos, bytes.data() + pos + kRecordHeaderSize,
                       static_cast<std::size_t>(length));
    pos += kRecordHeaderSize + length;
  }
  CheckChunksDisjoint();
  std::stable_sort(chunks_.begin(), chunks_.end(), [](const ChunkIndex& a, const ChunkIndex& b) {
    return a.start_ns < b.start_ns;
  });
  if (!have_counts_) {
    for (const auto& [id, channel] : channels_) counts_[id] = 0;
    std::vector<std::uint16_t> all;
    for (const auto& [id, channel] : channels_) all.push_back(id);
    ForEachMessage(all, [&](const MessageView& m) {
      ++counts_[m.channel->id];
      return true;
    });
  }
}

void FileReader::CheckChunksDisjoint() const {
  std::vector<std::pair<std::uint64_t, std::uint64_t>> spans;
  for (const ChunkIndex& c : chunks_) spans.emplace_back(c.offset, c.length);
  std::sort(spans.begin(), spans.end());
  for (std::size_t i = 1; i < spans.size(); ++i) {
    if (spans[i].first - spans[i - 1].first < spans[i - 1].second) {
      throw glio::InputError(
          fmt::format("{}: offset {}: the Chunk Index records of the summary put "
                      "two chunks here: expected disjoint chunks",
                      path_, spans[i].first));
    }
  }
}

void FileReader::ParseSummaryRecord(std::uint8_t opcode,
                                    std::uint64_t offset,
                                    const std::uint8_t* data,
                                    std::size_t size) {
  ByteReader r(data, size, path_, offset, opcode);
  if (opcode == kSchema) {
    Schema s;
    s.id = r.U16();
    s.name = r.String();
    s.encoding = r.String();
    s.data = r.String();
    schemas_[s.id] = s;
  } else if (opcode == kChannel) {
    Channel c;
    c.id = r.U16();
    c.schema_id = r.U16();
    c.topic = r.String();
    c.message_encoding = r.String();
    r.StringMap();
    channels_[c.id] = c;
  } else if (opcode == kChunkIndex) {
    ChunkIndex c;
    c.start_ns = r.U64();
    c.end_ns = r.U64();
    c.offset = r.U64();
    c.length = r.U64();
    c.message_index_offsets = r.U16U64Map();
    c.message_index_length = r.U64();
    c.compression = r.String();
    c.compressed_size = r.U64();
    c.uncompressed_size = r.U64();
    chunks_.push_back(c);
  } else if (opcode == kStatistics) {
    r.U64();                              // message count
    r.U16();                              // schemas
    for (int i = 0; i < 4; ++i) r.U32();  // channels, attachments, metadata, chunks
    r.U64();
    r.U64();
    counts_ = r.U16U64Map();
    have_counts_ = !counts_.empty();
  }
}

std::uint64_t FileReader::MessageCount(std::uint16_t channel_id) const {
  const auto it = counts_.find(channel_id);
  return it == counts_.end() ? 0 : it->second;
}

const std::uint8_t* FileReader::ReadChunk(const ChunkIndex& index, std::size_t* size) {
  const std::uint8_t* p = ReadAt(index.offset, index.length, data_end_, "Chunk");
  ByteReader r(p, static_cast<std::size_t>(index.length), path_, index.offset, kChunk);
  const std::uint8_t opcode = r.U8();
  const std::uint64_t length = r.U64();
  if (opcode != kChunk || length != index.length - kRecordHeaderSize) {
    r.Fail(
        fmt::format("the Chunk Index expects a Chunk of {} bytes here, found opcode 0x{:02x} "
                    "with {} bytes",
                    index.length, opcode, length));
  }
  r.U64();  // message start and end time (the index has them)
  r.U64();
  const std::uint64_t uncompressed_size = r.U64();
  const std::uint32_t crc = r.U32();
  const std::string compression = r.String();
  std::size_t n = 0;
  const std::uint8_t* compressed = r.Bytes64(&n);
  if (uncompressed_size > kMaxChunkBytes || uncompressed_size > 1024 * n + (1u << 20)) {
    r.Fail(
        fmt::format("uncompressed size {} for {} compressed bytes: expected at most 1 GiB and "
                    "1024x",
                    uncompressed_size, n));
  }
  const std::uint8_t* records = compressed;  // uncompressed: read in place
  if (!compression.empty() || n != uncompressed_size) {
    const std::string error = Decompress(compression, compressed, n,
                                         static_cast<std::size_t>(uncompressed_size), &records_);
    if (!error.empty()) r.Fail(error);
    records = records_.data();
  }
  const std::uint32_t actual = Crc32(0, records, static_cast<std::size_t>(uncompressed_size));
  if (crc != 0 && crc != actual) {
    r.Fail(
        fmt::format("CRC 0x{:08x} of the uncompressed records does not match the stored "
                    "0x{:08x}: corrupt file",
                    actual, crc));
  }
  *size = static_cast<std::size_t>(uncompressed_size);
  return records;
}

void FileReader::VisitChunk(const ChunkIndex& index,
                            const std::vector<std::uint16_t>& channel_ids,
                            const std::function<bool(const MessageView&)>& fn,
                            bool* stop) {
  std::size_t size = 0;
  const std::uint8_t* records = ReadChunk(index, &size);
  // (log time, position) of the wanted messages, then in log-time order (stable).
  std::vector<std::pair<std::uint64_t, std::size_t>> order;
  for (std::size_t pos = 0; pos < size;) {
    ByteReader head(records + pos, size - pos, path_, index.offset, kChunk);
    const std::uint8_t opcode = head.U8();
    const std::uint64_t length = head.U64();
    if (length > head.remaining()) {
      head.Fail(
          fmt::format("record at byte {} of the records: content length {} runs past the "
                      "chunk's end",
                      pos, length));
    }
    if (opcode == kMessage && length >= 22) {
      ByteReader m(records + pos + kRecordHeaderSize, length, path_, index.offset, kMessage);
      const std::uint16_t channel = m.U16();
      m.U32();
      if (std::find(channel_ids.begin(), channel_ids.end(), channel) != channel_ids.end()) {
        order.emplace_back(m.U64(), pos);
      }
    } else if (opcode == kMessage) {
      head.Fail(
          fmt::format("Message record at byte {} has {} bytes: expected at least 22", pos, length));
    }
    pos += kRecordHeaderSize + static_cast<std::size_t>(length);
  }
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [log_time_ns, pos] : order) {
    std::uint64_t length = 0;
    for (int i = 0; i < 8; ++i) length |= std::uint64_t{records[pos + 1 + i]} << (8 * i);
    ByteReader m(records + pos + kRecordHeaderSize, length, path_, index.offset, kMessage);
    MessageView view;
    const auto it = channels_.find(m.U16());
    if (it == channels_.end()) continue;
    view.channel = &it->second;
    view.sequence = m.U32();
    view.log_time_ns = m.U64();
    m.U64();  // publish time
    view.offset = index.offset;
    view.data = m.Rest(&view.size);
    if (!fn(view)) {
      *stop = true;
      return;
    }
  }
}

void FileReader::ForEachMessage(const std::vector<std::uint16_t>& channel_ids,
                                const std::function<bool(const MessageView&)>& fn) {
  const auto holds = [&](const ChunkIndex& c) {
    if (c.message_index_offsets.empty()) return true;  // no index: look inside
    for (std::uint16_t id : channel_ids) {
      if (c.message_index_offsets.count(id)) return true;
    }
    return false;
  };
  bool stop = false;
  for (const ChunkIndex& c : chunks_) {
    if (!holds(c)) continue;
    VisitChunk(c, channel_ids, fn, &stop);
    if (stop) return;
  }
}

}  // namespace datasets::internal::mcap
