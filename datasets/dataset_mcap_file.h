// An MCAP file written and read from the specification (https://mcap.dev/spec), streamed.
//
// Written layout: Magic, Header (profile "ros2"), then per chunk: Chunk (its schemas, channels
// and messages, CRC32 of the uncompressed records, optionally LZ4 or Zstandard), one Message
// Index per channel of the chunk; Metadata records; Data End (CRC32 of everything before it).
// Summary: every Schema and Channel, Statistics, Metadata Index, Chunk Index records; one
// Summary Offset per group; Footer (CRC32 of the summary); Magic. One chunk is held in memory.
//
// Reading checks both magics, the footer, the summary CRC and each chunk's CRC, and reads one
// chunk at a time through the chunk indexes. Every malformed input is a glio::InputError naming the
// file, the byte offset and record, and what was expected.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "datasets/dataset_mcap_records.h"

namespace datasets::internal::mcap {

struct Schema {
  std::uint16_t id = 0;
  std::string name;
  std::string encoding;
  std::string data;
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;
};

struct ChunkIndex {
  std::uint64_t start_ns = 0, end_ns = 0;
  std::uint64_t offset = 0, length = 0;  // of the Chunk record, opcode and length included
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;  // channel -> offset
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0, uncompressed_size = 0;
};

class FileWriter {
 public:
  // Throws glio::InputError when the file cannot be created.
  FileWriter(const std::string& path, Compression compression, std::size_t chunk_bytes);
  ~FileWriter();
  FileWriter(const FileWriter&) = delete;
  FileWriter& operator=(const FileWriter&) = delete;

  std::uint16_t AddSchema(const std::string& name,
                          const std::string& encoding,
                          const std::string& data);
  std::uint16_t AddChannel(std::uint16_t schema_id,
                           const std::string& topic,
                           const std::string& message_encoding);
  // Starts a Message record in the current chunk and returns the buffer its payload is appended
  // to; EndMessage closes it. log_time_ns must not decrease.
  std::vector<std::uint8_t>* BeginMessage(std::uint16_t channel_id,
                                          std::uint32_t sequence,
                                          std::uint64_t log_time_ns,
                                          std::uint64_t publish_time_ns);
  void EndMessage();
  void AddMetadata(const std::string& name, const std::map<std::string, std::string>& entries);
  // Writes the last chunk, the summary and the footer. Throws glio::InputError on I/O errors.
  void Close();

 private:
  void FlushChunk();
  void Out(const std::vector<std::uint8_t>& bytes, std::uint32_t* crc);
  void WriteSummary();

  std::string path_;
  std::FILE* file_ = nullptr;
  Compression compression_;
  std::size_t chunk_bytes_;
  std::uint64_t position_ = 0;
  std::uint32_t data_crc_ = 0;
  bool closed_ = false;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  // The open chunk: its records, message index entries per channel, time range.
  std::vector<std::uint8_t> chunk_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  std::size_t message_begin_ = 0;
  std::vector<ChunkIndex> chunks_;
  std::vector<std::pair<std::string, std::pair<std::uint64_t, std::uint64_t>>> metadata_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::uint64_t message_count_ = 0, first_ns_ = 0, last_ns_ = 0;
};

// One message as the reader hands it over (data valid during the callback only).
struct MessageView {
  const Channel* channel = nullptr;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t offset = 0;  // of the chunk that holds it
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

class FileReader {
 public:
  // Opens the file and reads its summary; throws glio::InputError for a bad or truncated file.
  explicit FileReader(const std::string& path);
  ~FileReader();
  FileReader(const FileReader&) = delete;
  FileReader& operator=(const FileReader&) = delete;

  const std::map<std::uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<std::uint16_t, Channel>& channels() const { return channels_; }
  // Messages per channel (Statistics, else counted from the message indexes).
  std::uint64_t MessageCount(std::uint16_t channel_id) const;
  // Calls fn for every message of `channel_ids` in log-time order within each chunk, chunks in
  // start-time order, reading only the chunks that hold one of them; stops when fn returns
  // false.
  void ForEachMessage(const std::vector<std::uint16_t>& channel_ids,
                      const std::function<bool(const MessageView&)>& fn);

 private:
  void Open();  // checks the magics and the footer, reads the summary
  void ReadSummary(std::uint64_t summary_start, std::uint64_t summary_end, std::uint32_t crc);
  void CheckChunksDisjoint() const;
  void ParseSummaryRecord(std::uint8_t opcode,
                          std::uint64_t offset,
                          const std::uint8_t* data,
                          std::size_t size);
  // Reads [offset, offset + size) into buffer_, checking that it lies within `limit`.
  const std::uint8_t* ReadAt(std::uint64_t offset,
                             std::uint64_t size,
                             std::uint64_t limit,
                             const char* what);
  // The uncompressed, CRC-checked records of a chunk (valid until the next read).
  const std::uint8_t* ReadChunk(const ChunkIndex& index, std::size_t* size);
  void VisitChunk(const ChunkIndex& index,
                  const std::vector<std::uint16_t>& channel_ids,
                  const std::function<bool(const MessageView&)>& fn,
                  bool* stop);

  std::string path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
  std::uint64_t data_end_ = 0;  // start of the summary: chunks lie before it
  std::vector<std::uint8_t> buffer_, records_;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  std::vector<ChunkIndex> chunks_;
  std::map<std::uint16_t, std::uint64_t> counts_;
  bool have_counts_ = false;
};

}  // namespace datasets::internal::mcap
