// MCAP building blocks: CRC32, compression, little-endian writing and bounds-checked reading.
#include "datasets/dataset_mcap_records.h"

#include <fmt/format.h>
#include <lz4frame.h>
#include <zstd.h>

#include <array>
#include <cstring>

#include "datasets/dataset.h"

namespace datasets::internal::mcap {
namespace {

using CrcTables = std::array<std::array<std::uint32_t, 256>, 8>;

// Slicing-by-8 tables: [0] is the byte-wise table, [k] advances a byte k more positions.
constexpr CrcTables MakeCrcTables() {
  CrcTables t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (c >> 1) ^ 0xEDB88320u : c >> 1;
    t[0][i] = c;
  }
  for (std::size_t i = 0; i < 256; ++i) {
    for (std::size_t k = 1; k < 8; ++k) t[k][i] = (t[k - 1][i] >> 8) ^ t[0][t[k - 1][i] & 0xFFu];
  }
  return t;
}

constexpr CrcTables kCrcTables = MakeCrcTables();

}  // namespace

std::string OpcodeName(std::uint8_t opcode) {
  static constexpr const char* kNames[] = {
      "Header",     "Footer",        "Schema",         "Channel",        "Message",
      "Chunk",      "Message Index", "Chunk Index",    "Attachment",     "Attachment Index",
      "Statistics", "Metadata",      "Metadata Index", "Summary Offset", "Data End"};
  if (opcode >= kHeader && opcode <= kDataEnd) return kNames[opcode - 1];
  return fmt::format("opcode 0x{:02x}", opcode);
}

std::uint32_t Crc32(std::uint32_t crc, const std::uint8_t* p, std::size_t size) {
  const auto& t = kCrcTables;
  crc = ~crc;
  while (size >= 8) {
    std::uint32_t lo, hi;
    std::memcpy(&lo, p, 4);
    std::memcpy(&hi, p + 4, 4);
    lo ^= crc;
    crc = t[7][lo & 0xFF] ^ t[6][(lo >> 8) & 0xFF] ^ t[5][(lo >> 16) & 0xFF] ^ t[4][lo >> 24] ^
          t[3][hi & 0xFF] ^ t[2][(hi >> 8) & 0xFF] ^ t[1][(hi >> 16) & 0xFF] ^ t[0][hi >> 24];
    p += 8;
    size -= 8;
  }
  while (size-- > 0) crc = (crc >> 8) ^ t[0][(crc ^ *p++) & 0xFF];
  return ~crc;
}

namespace {

// A 32x32 matrix over GF(2) as 32 columns: Apply(m, v) = m * v.
using Gf2Matrix = std::array<std::uint32_t, 32>;

std::uint32_t Apply(const Gf2Matrix& m, std::uint32_t v) {
  std::uint32_t out = 0;
  for (int i = 0; v != 0; ++i, v >>= 1) {
    if (v & 1u) out ^= m[i];
  }
  return out;
}

Gf2Matrix Square(const Gf2Matrix& m) {
  Gf2Matrix out{};
  for (int i = 0; i < 32; ++i) out[i] = Apply(m, m[i]);
  return out;
}

}  // namespace

std::uint32_t Crc32Combine(std::uint32_t crc_a, std::uint32_t crc_b, std::uint64_t size_b) {
  // The register after one zero bit: shift right, xor the polynomial when a 1 falls out.
  Gf2Matrix op{};
  op[0] = 0xEDB88320u;
  for (int i = 1; i < 32; ++i) op[i] = 1u << (i - 1);
  op = Square(Square(Square(op)));  // one zero byte
  for (std::uint64_t n = size_b; n != 0; n >>= 1) {
    if (n & 1u) crc_a = Apply(op, crc_a);
    op = Square(op);
  }
  return crc_a ^ crc_b;
}

const char* CompressionName(Compression compression) {
  switch (compression) {
    case Compression::kLz4:
      return "lz4";
    case Compression::kZstd:
      return "zstd";
    case Compression::kNone:
      break;
  }
  return "";
}

std::vector<std::uint8_t> Compress(Compression compression, const std::vector<std::uint8_t>& in) {
  std::vector<std::uint8_t> out;
  if (compression == Compression::kLz4) {
    LZ4F_preferences_t prefs{};
    prefs.frameInfo.contentSize = in.size();
    out.resize(LZ4F_compressFrameBound(in.size(), &prefs));
    const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), &prefs);
    if (LZ4F_isError(n)) throw glio::InputError(fmt::format("lz4: {}", LZ4F_getErrorName(n)));
    out.resize(n);
  } else if (compression == Compression::kZstd) {
    out.resize(ZSTD_compressBound(in.size()));
    const std::size_t n = ZSTD_compress(out.data(), out.size(), in.data(), in.size(), 3);
    if (ZSTD_isError(n)) throw glio::InputError(fmt::format("zstd: {}", ZSTD_getErrorName(n)));
    out.resize(n);
  } else {
    out = in;
  }
  return out;
}

namespace {

std::string DecompressLz4(const std::uint8_t* data,
                          std::size_t data_size,
                          std::vector<std::uint8_t>* out) {
  // One context per thread, reset for each frame: a context allocates its block buffers (4 MiB
  // for a bag's frames) when it reads a frame's header, and decodes a block shorter than that
  // buffer through it, so a new context per chunk faulted those pages in for every chunk (a
  // 400 MB LZ4 bag: 0.7 s to decompress, 0.2 s with the context kept).
  struct Context {
    LZ4F_dctx* ctx = nullptr;
    ~Context() { LZ4F_freeDecompressionContext(ctx); }
  };
  thread_local Context context;
  if (context.ctx == nullptr &&
      LZ4F_isError(LZ4F_createDecompressionContext(&context.ctx, LZ4F_VERSION))) {
    context.ctx = nullptr;
    return "no lz4 context";
  }
  LZ4F_dctx* ctx = context.ctx;
  LZ4F_resetDecompressionContext(ctx);
  std::size_t in_pos = 0, out_pos = 0, hint = 1;
  std::string error;
  // The whole output is one buffer that stays in place (LZ4F skips its dictionary copies).
  LZ4F_decompressOptions_t options{};
  options.stableDst = 1;
  while (hint != 0 && error.empty()) {
    std::size_t in_n = data_size - in_pos, out_n = out->size() - out_pos;
    if (in_n == 0) {
      error = "the lz4 frame ends early";
      break;
    }
    hint = LZ4F_decompress(ctx, out->data() + out_pos, &out_n, data + in_pos, &in_n, &options);
    if (LZ4F_isError(hint)) error = std::string("lz4: ") + LZ4F_getErrorName(hint);
    in_pos += in_n;
    out_pos += out_n;
    if (error.empty() && hint != 0 && in_n == 0 && out_n == 0)
      error = "lz4 output larger than declared";
  }
  if (error.empty() && out_pos != out->size()) error = "lz4 output shorter than declared";
  return error;
}

}  // namespace

std::string Decompress(const std::string& compression,
                       const std::uint8_t* data,
                       std::size_t data_size,
                       std::size_t size,
                       std::vector<std::uint8_t>* out) {
  out->resize(size);
  if (compression.empty()) {
    if (data_size != size) return "uncompressed size differs from the records' size";
    if (size > 0) std::memcpy(out->data(), data, size);
    return "";
  }
  if (compression == "lz4") return DecompressLz4(data, data_size, out);
  if (compression == "zstd") {
    const std::size_t n = ZSTD_decompress(out->data(), size, data, data_size);
    if (ZSTD_isError(n)) return std::string("zstd: ") + ZSTD_getErrorName(n);
    return n == size ? "" : "zstd output shorter than declared";
  }
  return fmt::format("compression '{}': expected '', 'lz4' or 'zstd'", compression);
}

void ByteWriter::Int(std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out_->push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

void ByteWriter::Raw(const void* data, std::size_t size) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  out_->insert(out_->end(), p, p + size);
}

void ByteWriter::String(const std::string& s) {
  U32(static_cast<std::uint32_t>(s.size()));
  Raw(s.data(), s.size());
}

void ByteWriter::StringMap(const std::map<std::string, std::string>& map) {
  const std::size_t begin = BeginLength();
  for (const auto& [key, value] : map) {
    String(key);
    String(value);
  }
  EndLength(begin);
}

void ByteWriter::U16U64Map(const std::map<std::uint16_t, std::uint64_t>& map) {
  const std::size_t begin = BeginLength();
  for (const auto& [key, value] : map) {
    U16(key);
    U64(value);
  }
  EndLength(begin);
}

std::size_t ByteWriter::BeginRecord(Opcode opcode) {
  U8(opcode);
  const std::size_t begin = out_->size();
  U64(0);
  return begin;
}

void ByteWriter::EndRecord(std::size_t begin) {
  const std::uint64_t length = out_->size() - begin - 8;
  for (int i = 0; i < 8; ++i) (*out_)[begin + i] = static_cast<std::uint8_t>(length >> (8 * i));
}

std::size_t ByteWriter::BeginLength() {
  const std::size_t begin = out_->size();
  U32(0);
  return begin;
}

void ByteWriter::EndLength(std::size_t begin) {
  const auto length = static_cast<std::uint32_t>(out_->size() - begin - 4);
  for (int i = 0; i < 4; ++i) (*out_)[begin + i] = static_cast<std::uint8_t>(length >> (8 * i));
}

void ByteReader::Fail(const std::string& what) const {
  throw glio::InputError(
      fmt::format("{}: offset {}: {} record: {}", *path_, offset_, OpcodeName(opcode_), what));
}

std::uint64_t ByteReader::Int(int bytes) {
  std::size_t n = 0;
  const std::uint8_t* p = Take(static_cast<std::uint64_t>(bytes), &n);
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

const std::uint8_t* ByteReader::Take(std::uint64_t n, std::size_t* size) {
  if (n > size_ - pos_) {
    Fail(fmt::format("expected {} more bytes at byte {} of its {}-byte content", n, pos_, size_));
  }
  const std::uint8_t* p = data_ + pos_;
  pos_ += static_cast<std::size_t>(n);
  *size = static_cast<std::size_t>(n);
  return p;
}

std::string ByteReader::String() {
  std::size_t n = 0;
  const std::uint8_t* p = Bytes32(&n);
  return std::string(reinterpret_cast<const char*>(p), n);
}

std::map<std::string, std::string> ByteReader::StringMap() {
  std::size_t n = 0;
  const std::uint8_t* p = Bytes32(&n);
  ByteReader entries(p, n, *path_, offset_, opcode_);
  std::map<std::string, std::string> map;
  while (entries.remaining() > 0) {
    std::string key = entries.String();
    map[key] = entries.String();
  }
  return map;
}

std::map<std::uint16_t, std::uint64_t> ByteReader::U16U64Map() {
  std::size_t n = 0;
  const std::uint8_t* p = Bytes32(&n);
  ByteReader entries(p, n, *path_, offset_, opcode_);
  std::map<std::uint16_t, std::uint64_t> map;
  while (entries.remaining() > 0) {
    const std::uint16_t key = entries.U16();
    map[key] = entries.U64();
  }
  return map;
}

}  // namespace datasets::internal::mcap
