// Bad MCAP input: a truncated file, a bad magic, a chunk whose CRC does not match, an unknown
// chunk compression, a message encoding that is not CDR, a schema that is not ROS 2 and a
// truncated CDR message are each a glio::InputError naming the file, the offset or record and what
// was expected; never a crash.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "datasets/dataset.h"
#include "datasets/dataset_mcap_file.h"
#include "tests/datasets/compare.h"
#include "tests/datasets/synthetic_log.h"

namespace {

namespace mcap = datasets::internal::mcap;
using glio_test::Bytes;
using glio_test::ReadError;
using glio_test::TempPath;

void Put(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

// A valid recording of the synthetic log (LZ4 chunks when asked).
std::string Recording(const std::string& name, bool lz4) {
  const std::string path = TempPath(name);
  datasets::WriteOptions options;
  options.format = datasets::DatasetFormat::kMcap;
  options.lz4 = lz4;
  datasets::WriteDataset(path, glio_test::SyntheticLog(0.5, 2000, 41), options);
  return path;
}

#define EXPECT_ERROR(path, text)                                                        \
  do {                                                                                  \
    const std::string error = ReadError(path);                                          \
    EXPECT_NE(error.find(text), std::string::npos) << "'" << text << "' in: " << error; \
    EXPECT_EQ(error.rfind((path) + ": ", 0), 0u) << error;                              \
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;                            \
  } while (0)

TEST(DatasetMcapBadInput, TruncatedFileIsAnError) {
  const std::string path = Recording("truncated.mcap", false);
  const std::string good = Bytes(path);
  for (double keep : {0.99, 0.5, 0.1}) {
    Put(path, good.substr(0, static_cast<std::size_t>(static_cast<double>(good.size()) * keep)));
    EXPECT_ERROR(path, "no closing magic: truncated");
  }
  Put(path, good.substr(0, 30));
  EXPECT_ERROR(path, "truncated: 30 bytes, expected at least 45");
  std::filesystem::remove(path);
}

TEST(DatasetMcapBadInput, BadMagicIsAnError) {
  const std::string path = Recording("magic.mcap", false);
  std::string bytes = Bytes(path);
  bytes[6] = '\n';
  Put(path, bytes);
  EXPECT_ERROR(path, "offset 0: bad magic: expected 89 4D 43 41 50 30 0D 0A");
  Put(path, "#ROSBAG V2.0\n");  // a .mcap name decides the format
  EXPECT_ERROR(path, "bad magic");
  std::filesystem::remove(path);
}

TEST(DatasetMcapBadInput, ABadFileLeavesNoFileOpen) {
  const auto open_files = [] {
    const std::filesystem::directory_iterator fds("/proc/self/fd");
    return std::distance(begin(fds), end(fds));
  };
  const std::string path = Recording("leak.mcap", false);
  const std::string good = Bytes(path);
  const auto before = open_files();
  for (std::size_t keep : {good.size() / 2, std::size_t{30}}) {
    Put(path, good.substr(0, keep));
    for (int i = 0; i < 20; ++i) EXPECT_NE(ReadError(path), "");
  }
  EXPECT_EQ(open_files(), before);
  std::filesystem::remove(path);
}

TEST(DatasetMcapBadInput, ChunkCrcMismatchIsAnError) {
  for (bool lz4 : {false, true}) {
    const std::string path = Recording("crc.mcap", lz4);
    const std::string good = Bytes(path);
    // Flip one bit of a point in the middle of the file: inside a chunk's records, which the
    // uncompressed file stores as they are (an LZ4 frame decodes to other bytes or fails).
    std::string bytes = good;
    bytes[good.size() / 2] = static_cast<char>(bytes[good.size() / 2] ^ 0x01);
    Put(path, bytes);
    const std::string error = ReadError(path);
    EXPECT_NE(error.find(": Chunk record: "), std::string::npos) << error;
    if (!lz4) {
      EXPECT_NE(error.find("CRC 0x"), std::string::npos) << error;
      EXPECT_NE(error.find("does not match the stored"), std::string::npos) << error;
    }
    std::filesystem::remove(path);
  }
}

TEST(DatasetMcapBadInput, UnknownCompressionIsAnError) {
  const std::string path = Recording("compression.mcap", true);
  std::string bytes = Bytes(path);
  const std::size_t at = bytes.find(std::string("\x03\0\0\0lz4", 7));  // the first Chunk's
  ASSERT_NE(at, std::string::npos);
  bytes[at + 6] = '5';
  Put(path, bytes);
  EXPECT_ERROR(path, "Chunk record: compression 'lz5': expected '', 'lz4' or 'zstd'");
  std::filesystem::remove(path);
}

// A one-channel file of our writer with the given schema and encodings.
std::string OneChannel(const std::string& name,
                       const std::string& schema_name,
                       const std::string& schema_encoding,
                       const std::string& message_encoding,
                       const std::string& payload) {
  const std::string path = TempPath(name);
  mcap::FileWriter file(path, mcap::Compression::kNone, 1 << 20);
  const std::uint16_t schema = file.AddSchema(schema_name, schema_encoding, "uint8 x\n");
  const std::uint16_t channel = file.AddChannel(schema, "/points", message_encoding);
  std::vector<std::uint8_t>* out = file.BeginMessage(channel, 0, 1000, 1000);
  out->insert(out->end(), payload.begin(), payload.end());
  file.EndMessage();
  file.Close();
  return path;
}

TEST(DatasetMcapBadInput, EncodingsThatAreNotRos2AreErrors) {
  const std::string json =
      OneChannel("json.mcap", "sensor_msgs/msg/PointCloud2", "ros2msg", "json", "{}");
  EXPECT_ERROR(json, "Channel 1 (/points) has message encoding 'json': expected 'cdr' (ROS 2)");
  const std::string ros1 =
      OneChannel("ros1.mcap", "sensor_msgs/PointCloud2", "ros1msg", "ros1", "xyz");
  EXPECT_ERROR(ros1,
               "Schema 1 'sensor_msgs/PointCloud2' (channel /points) has encoding "
               "'ros1msg': expected 'ros2msg' or 'ros2idl' (a ROS 2 schema)");
  const std::string cut = OneChannel("cdr.mcap", "sensor_msgs/msg/PointCloud2", "ros2msg", "cdr",
                                     std::string("\0\1\0\0\0\0", 6));
  EXPECT_ERROR(cut, "/points message at log time 1000 ns: CDR data of 6 bytes ends at byte 4");
  const std::string big_endian = OneChannel("be.mcap", "sensor_msgs/msg/PointCloud2", "ros2msg",
                                            "cdr", std::string("\0\0\0\0", 4));
  EXPECT_ERROR(big_endian, "CDR encapsulation 00 00: expected 00 01 (little-endian CDR");
  for (const std::string& p : {json, ros1, cut, big_endian}) std::filesystem::remove(p);
}

#undef EXPECT_ERROR

}  // namespace
