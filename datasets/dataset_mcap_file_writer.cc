// MCAP writer: chunked, indexed, with a summary section (layout: datasets/dataset_mcap_file.h).
#include <fmt/format.h>

#include <cerrno>
#include <cstring>

#include "datasets/dataset.h"
#include "datasets/dataset_mcap_file.h"

namespace datasets::internal::mcap {
namespace {

// Schema and Channel records, written into the chunk that first uses them and into the summary.
void PutSchema(const Schema& s, ByteWriter* w) {
  const std::size_t begin = w->BeginRecord(kSchema);
  w->U16(s.id);
  w->String(s.name);
  w->String(s.encoding);
  w->String(s.data);  // u32 length + bytes, as a string
  w->EndRecord(begin);
}

void PutChannel(const Channel& c, ByteWriter* w) {
  const std::size_t begin = w->BeginRecord(kChannel);
  w->U16(c.id);
  w->U16(c.schema_id);
  w->String(c.topic);
  w->String(c.message_encoding);
  w->StringMap({});
  w->EndRecord(begin);
}

}  // namespace

FileWriter::FileWriter(const std::string& path, Compression compression, std::size_t chunk_bytes)
    : path_(path), compression_(compression), chunk_bytes_(chunk_bytes) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    throw glio::InputError(
        fmt::format("{}: cannot create MCAP file: {}", path, std::strerror(errno)));
  }
  std::vector<std::uint8_t> head(std::begin(kMagic), std::end(kMagic));
  ByteWriter w(&head);
  const std::size_t begin = w.BeginRecord(kHeader);
  w.String("ros2");      // profile
  w.String("glio-sim");  // library
  w.EndRecord(begin);
  try {
    Out(head, &data_crc_);
  } catch (const glio::InputError&) {  // the destructor does not run for a constructor that throws
    std::fclose(file_);
    std::remove(path.c_str());
    throw;
  }
}

FileWriter::~FileWriter() {
  if (file_ == nullptr) return;
  std::fclose(file_);
  if (!closed_) std::remove(path_.c_str());  // a file without summary and footer is no MCAP
}

void FileWriter::Out(const std::vector<std::uint8_t>& bytes, std::uint32_t* crc) {
  if (bytes.empty()) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    throw glio::InputError(
        fmt::format("{}: write failed at offset {}: {}", path_, position_, std::strerror(errno)));
  }
  if (crc != nullptr) *crc = Crc32(*crc, bytes.data(), bytes.size());
  position_ += bytes.size();
}

std::uint16_t FileWriter::AddSchema(const std::string& name,
                                    const std::string& encoding,
                                    const std::string& data) {
  Schema s{static_cast<std::uint16_t>(schemas_.size() + 1), name, encoding, data};
  ByteWriter w(&chunk_);
  PutSchema(s, &w);
  schemas_.push_back(s);
  return s.id;
}

std::uint16_t FileWriter::AddChannel(std::uint16_t schema_id,
                                     const std::string& topic,
                                     const std::string& message_encoding) {
  Channel c{static_cast<std::uint16_t>(channels_.size() + 1), schema_id, topic, message_encoding};
  ByteWriter w(&chunk_);
  PutChannel(c, &w);
  channels_.push_back(c);
  return c.id;
}

std::vector<std::uint8_t>* FileWriter::BeginMessage(std::uint16_t channel_id,
                                                    std::uint32_t sequence,
                                                    std::uint64_t log_time_ns,
                                                    std::uint64_t publish_time_ns) {
  if (chunk_index_.empty()) chunk_start_ns_ = log_time_ns;
  chunk_end_ns_ = log_time_ns;
  if (message_count_ == 0) first_ns_ = log_time_ns;
  last_ns_ = log_time_ns;
  ++message_count_;
  ++channel_counts_[channel_id];
  message_begin_ = chunk_.size() + 1;  // the length field, after the opcode
  chunk_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
  ByteWriter w(&chunk_);
  w.BeginRecord(kMessage);
  w.U16(channel_id);
  w.U32(sequence);
  w.U64(log_time_ns);
  w.U64(publish_time_ns);
  return &chunk_;
}

void FileWriter::EndMessage() {
  ByteWriter(&chunk_).EndRecord(message_begin_);
  if (chunk_.size() >= chunk_bytes_) FlushChunk();
}

void FileWriter::FlushChunk() {
  if (chunk_.empty()) return;
  ChunkIndex index;
  index.start_ns = chunk_start_ns_;
  index.end_ns = chunk_end_ns_;
  index.offset = position_;
  index.compression = CompressionName(compression_);
  index.uncompressed_size = chunk_.size();
  const std::uint32_t crc = Crc32(0, chunk_.data(), chunk_.size());
  std::vector<std::uint8_t> compressed;
  if (compression_ != Compression::kNone) compressed = Compress(compression_, chunk_);
  const std::vector<std::uint8_t>& records =
      compression_ == Compression::kNone ? chunk_ : compressed;
  index.compressed_size = records.size();
  std::vector<std::uint8_t> head;
  ByteWriter w(&head);
  w.U8(kChunk);
  const std::uint64_t content = 8 + 8 + 8 + 4 + 4 + index.compression.size() + 8 + records.size();
  w.U64(content);
  w.U64(index.start_ns);
  w.U64(index.end_ns);
  w.U64(index.uncompressed_size);
  w.U32(crc);
  w.String(index.compression);
  w.U64(records.size());
  Out(head, &data_crc_);
  if (compression_ == Compression::kNone) {
    Out(records, nullptr);  // the records' CRC is known: no second pass over them
    data_crc_ = Crc32Combine(data_crc_, crc, records.size());
  } else {
    Out(records, &data_crc_);
  }
  index.length = kRecordHeaderSize + content;
  // One Message Index per channel of the chunk (offsets into the uncompressed records).
  std::vector<std::uint8_t> indexes;
  ByteWriter iw(&indexes);
  for (const auto& [channel, entries] : chunk_index_) {
    index.message_index_offsets[channel] = position_ + indexes.size();
    const std::size_t begin = iw.BeginRecord(kMessageIndex);
    iw.U16(channel);
    const std::size_t array = iw.BeginLength();
    for (const auto& [log_time_ns, offset] : entries) {
      iw.U64(log_time_ns);
      iw.U64(offset);
    }
    iw.EndLength(array);
    iw.EndRecord(begin);
  }
  index.message_index_length = indexes.size();
  Out(indexes, &data_crc_);
  chunks_.push_back(index);
  chunk_.clear();
  chunk_index_.clear();
}

void FileWriter::AddMetadata(const std::string& name,
                             const std::map<std::string, std::string>& entries) {
  FlushChunk();
  std::vector<std::uint8_t> record;
  ByteWriter w(&record);
  const std::size_t begin = w.BeginRecord(kMetadata);
  w.String(name);
  w.StringMap(entries);
  w.EndRecord(begin);
  metadata_.push_back({name, {position_, record.size()}});
  Out(record, &data_crc_);
}

void FileWriter::Close() {
  if (closed_) return;
  FlushChunk();
  std::vector<std::uint8_t> end;
  ByteWriter w(&end);
  const std::size_t begin = w.BeginRecord(kDataEnd);
  w.U32(data_crc_);  // of every byte before this record, the leading magic included
  w.EndRecord(begin);
  Out(end, nullptr);
  WriteSummary();
  if (std::fflush(file_) != 0 || std::ferror(file_) != 0) {
    throw glio::InputError(fmt::format("{}: write failed: {}", path_, std::strerror(errno)));
  }
  closed_ = true;
}

void FileWriter::WriteSummary() {
  const std::uint64_t summary_start = position_;
  std::vector<std::uint8_t> s;
  ByteWriter w(&s);
  struct Group {
    Opcode opcode;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  const auto group = [&](Opcode opcode, const auto& write_records) {
    const std::size_t start = s.size();
    write_records();
    if (s.size() > start) groups.push_back({opcode, summary_start + start, s.size() - start});
  };
  group(kSchema, [&] {
    for (const Schema& x : schemas_) PutSchema(x, &w);
  });
  group(kChannel, [&] {
    for (const Channel& c : channels_) PutChannel(c, &w);
  });
  group(kStatistics, [&] {
    const std::size_t b = w.BeginRecord(kStatistics);
    w.U64(message_count_);
    w.U16(static_cast<std::uint16_t>(schemas_.size()));
    w.U32(static_cast<std::uint32_t>(channels_.size()));
    w.U32(0);  // attachments
    w.U32(static_cast<std::uint32_t>(metadata_.size()));
    w.U32(static_cast<std::uint32_t>(chunks_.size()));
    w.U64(first_ns_);
    w.U64(last_ns_);
    w.U16U64Map(channel_counts_);
    w.EndRecord(b);
  });
  group(kMetadataIndex, [&] {
    for (const auto& [name, where] : metadata_) {
      const std::size_t b = w.BeginRecord(kMetadataIndex);
      w.U64(where.first);
      w.U64(where.second);
      w.String(name);
      w.EndRecord(b);
    }
  });
  group(kChunkIndex, [&] {
    for (const ChunkIndex& c : chunks_) {
      const std::size_t b = w.BeginRecord(kChunkIndex);
      w.U64(c.start_ns);
      w.U64(c.end_ns);
      w.U64(c.offset);
      w.U64(c.length);
      w.U16U64Map(c.message_index_offsets);
      w.U64(c.message_index_length);
      w.String(c.compression);
      w.U64(c.compressed_size);
      w.U64(c.uncompressed_size);
      w.EndRecord(b);
    }
  });
  const std::uint64_t summary_offset_start = summary_start + s.size();
  for (const Group& g : groups) {
    const std::size_t b = w.BeginRecord(kSummaryOffset);
    w.U8(g.opcode);
    w.U64(g.start);
    w.U64(g.length);
    w.EndRecord(b);
  }
  w.U8(kFooter);
  w.U64(kFooterContentSize);
  w.U64(summary_start);
  w.U64(summary_offset_start);
  w.U32(Crc32(0, s.data(), s.size()));  // summary and summary offsets, footer up to here
  w.Raw(kMagic, sizeof(kMagic));
  Out(s, nullptr);
}

}  // namespace datasets::internal::mcap
