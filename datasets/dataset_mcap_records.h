// MCAP building blocks (https://mcap.dev/spec, major version 0): record opcodes, little-endian
// field writing and bounds-checked reading, CRC32 and chunk compression (LZ4 frame, Zstandard).
//
// A record is <opcode u8><content length u64><content>. Strings are <u32 length><bytes>; byte
// arrays <u32 or u64 length><bytes> as each record says; maps and arrays <u32 byte length>
// followed by their entries. All integers are little-endian.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace datasets::internal::mcap {

inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
inline constexpr std::size_t kRecordHeaderSize = 9;  // opcode + content length
// Footer record: summary_start u64, summary_offset_start u64, summary_crc u32.
inline constexpr std::size_t kFooterContentSize = 20;

enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// Name of a record kind for error messages ("Chunk", "opcode 0x42").
std::string OpcodeName(std::uint8_t opcode);

// CRC-32 (ISO-HDLC, reflected polynomial 0xEDB88320), continued from `crc` (0 to start).
std::uint32_t Crc32(std::uint32_t crc, const std::uint8_t* data, std::size_t size);
// The CRC-32 of A followed by B from crc_a = CRC(A), crc_b = CRC(B) and B's length, without
// reading B again: crc_a advanced through size_b zero bytes (a linear map over GF(2)), xor crc_b.
std::uint32_t Crc32Combine(std::uint32_t crc_a, std::uint32_t crc_b, std::uint64_t size_b);

enum class Compression { kNone, kLz4, kZstd };
const char* CompressionName(Compression compression);  // "", "lz4", "zstd"

// Compresses `data` as one LZ4 frame or one Zstandard frame (deterministic: fixed settings).
std::vector<std::uint8_t> Compress(Compression compression, const std::vector<std::uint8_t>& data);
// Decompresses to exactly `size` bytes; returns "" on success, else what went wrong.
std::string Decompress(const std::string& compression,
                       const std::uint8_t* data,
                       std::size_t data_size,
                       std::size_t size,
                       std::vector<std::uint8_t>* out);

// Appends little-endian fields to a byte vector.
class ByteWriter {
 public:
  explicit ByteWriter(std::vector<std::uint8_t>* out) : out_(out) {}
  void U8(std::uint8_t v) { out_->push_back(v); }
  void U16(std::uint16_t v) { Int(v, 2); }
  void U32(std::uint32_t v) { Int(v, 4); }
  void U64(std::uint64_t v) { Int(v, 8); }
  void Raw(const void* data, std::size_t size);
  void String(const std::string& s);
  void StringMap(const std::map<std::string, std::string>& map);
  void U16U64Map(const std::map<std::uint16_t, std::uint64_t>& map);
  // Starts a record; EndRecord fills in its content length.
  std::size_t BeginRecord(Opcode opcode);
  void EndRecord(std::size_t begin);
  // Starts a u32 byte-length prefix (maps, arrays); EndLength fills it in.
  std::size_t BeginLength();
  void EndLength(std::size_t begin);

 private:
  void Int(std::uint64_t v, int bytes);
  std::vector<std::uint8_t>* out_;
};

// Bounds-checked little-endian reading of one record's content. A read past the end throws
// glio::InputError naming the file, the record's offset and kind, and the bytes expected.
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data,
             std::size_t size,
             const std::string& path,
             std::uint64_t offset,
             std::uint8_t opcode)
      : data_(data), size_(size), path_(&path), offset_(offset), opcode_(opcode) {}
  std::uint8_t U8() { return static_cast<std::uint8_t>(Int(1)); }
  std::uint16_t U16() { return static_cast<std::uint16_t>(Int(2)); }
  std::uint32_t U32() { return static_cast<std::uint32_t>(Int(4)); }
  std::uint64_t U64() { return Int(8); }
  std::string String();
  // A byte array with a u32 (or u64) length prefix; returns its start, sets *size.
  const std::uint8_t* Bytes32(std::size_t* size) { return Take(U32(), size); }
  const std::uint8_t* Bytes64(std::size_t* size) { return Take(U64(), size); }
  std::map<std::string, std::string> StringMap();
  std::map<std::uint16_t, std::uint64_t> U16U64Map();
  // The rest of the record.
  const std::uint8_t* Rest(std::size_t* size) { return Take(size_ - pos_, size); }
  std::size_t remaining() const { return size_ - pos_; }
  // Throws glio::InputError "<path>: offset <offset>: <record> record: <what>".
  [[noreturn]] void Fail(const std::string& what) const;

 private:
  std::uint64_t Int(int bytes);
  const std::uint8_t* Take(std::uint64_t n, std::size_t* size);
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  const std::string* path_;
  std::uint64_t offset_;
  std::uint8_t opcode_;
};

}  // namespace datasets::internal::mcap
