// The bag structure check (datasets/dataset_bag_check.cc): a bag whose lengths, header fields,
// index entries or chunk sizes break the version 2.0 format is one glio::InputError naming the
// file and the byte, before rosbag reads it; every well-formed bag, bz2 chunks included, reads.
// The bounded ROS1 message decoder (DecodeRos1) reads what roscpp writes.
#include <fmt/format.h>
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/input_error.h"
#include "datasets/dataset.h"
#include "datasets/dataset_mcap_cdr.h"
#include "tests/datasets/compare.h"
#include "tests/datasets/synthetic_log.h"

namespace {

using glio_test::ReadError;
using glio_test::TempPath;

std::uint32_t U32(const std::string& b, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

void PutU32(std::string* b, std::size_t at, std::uint32_t v) { std::memcpy(b->data() + at, &v, 4); }

// A top-level record of a v2.0 bag, found by the format's lengths (ROS wiki, Bags/Format/2.0).
struct RecordAt {
  std::size_t at = 0;
  std::string header;
  std::size_t data_at = 0;
  std::uint32_t data_len = 0;
  char op() const {
    const std::size_t i = header.find("op=");
    return i == std::string::npos ? '\0' : header[i + 3];
  }
};

std::vector<RecordAt> TopLevelRecords(const std::string& b) {
  std::vector<RecordAt> records;
  for (std::size_t at = 13; at + 8 <= b.size();) {
    RecordAt r;
    r.at = at;
    const std::uint32_t header_len = U32(b, at);
    r.header = b.substr(at + 4, header_len);
    r.data_len = U32(b, at + 4 + header_len);
    r.data_at = at + 8 + header_len;
    records.push_back(r);
    at = r.data_at + r.data_len;
  }
  return records;
}

const RecordAt& First(const std::vector<RecordAt>& records, char op) {
  for (const RecordAt& r : records) {
    if (r.op() == op) return r;
  }
  ADD_FAILURE() << "no record of op " << int(op);
  return records.front();
}

void Write(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string WrittenBag(const std::string& name, bool lz4) {
  const std::string path = TempPath(name);
  datasets::WriteOptions options;
  options.lz4 = lz4;
  datasets::WriteDataset(path, glio_test::SyntheticLog(0.5, 200, 41), options);
  return path;
}

// The error of reading `bytes` as a bag; it must name the file and carry `expected`.
void ExpectError(const std::string& path, const std::string& bytes, const std::string& expected) {
  Write(path, bytes);
  const std::string error = ReadError(path);
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_NE(error.find(expected), std::string::npos) << "expected '" << expected << "': " << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
}

TEST(DatasetBagCheck, CorruptLengthsFieldsAndOffsetsNameTheByte) {
  const std::string good_path = WrittenBag("check_good.bag", false);
  const std::string good = glio_test::Bytes(good_path);
  ASSERT_EQ(ReadError(good_path), "");
  const std::vector<RecordAt> records = TopLevelRecords(good);
  const std::string path = TempPath("check_bad.bag");

  // A chunk's header length of a gigabyte: rosbag would allocate it before reading.
  const RecordAt& chunk = First(records, '\x05');
  std::string b = good;
  PutU32(&b, chunk.at, 1u << 30);
  ExpectError(path, b, fmt::format("record at byte {} has a header length past the end", chunk.at));

  // A header field longer than its header (ros::Header::parse read past it).
  b = good;
  PutU32(&b, chunk.at + 4, static_cast<std::uint32_t>(chunk.header.size()));
  ExpectError(path, b,
              fmt::format("record at byte {} has a field at its byte 0 that runs past", chunk.at));

  // An index entry off its chunk's records (rosbag read the message there unbounded): the first
  // entry of the first index record points one byte past its message.
  const RecordAt& index = First(records, '\x04');
  b = good;
  PutU32(&b, index.data_at + 8, U32(good, index.data_at + 8) + 1);
  ExpectError(path, b,
              fmt::format("record at byte {} has index entry 0 at chunk offset", index.at));

  // The bag header's index position inside a record.
  const RecordAt& header = records.front();
  const std::size_t index_pos = header.header.find("index_pos=") + 10;
  b = good;
  std::uint64_t pos = 0;
  std::memcpy(&pos, b.data() + header.at + 4 + index_pos, 8);
  ++pos;
  std::memcpy(b.data() + header.at + 4 + index_pos, &pos, 8);
  ExpectError(path, b, fmt::format("index position {} is not the start of a record", pos));

  // Not a v2.0 bag.
  b = good;
  b.replace(0, 12, "#ROSBAG V1.2");
  ExpectError(path, b, "not a version 2.0 ROS bag");

  // A record inside the chunk whose length runs past the chunk.
  b = good;
  PutU32(&b, chunk.data_at, chunk.data_len);
  ExpectError(path, b, fmt::format("of the chunk at byte {} has a header length past", chunk.at));
  std::filesystem::remove(path);
  std::filesystem::remove(good_path);
}

TEST(DatasetBagCheck, CorruptCompressedChunkNamesTheChunk) {
  const std::string good_path = WrittenBag("check_lz4.bag", true);
  const std::string good = glio_test::Bytes(good_path);
  ASSERT_EQ(ReadError(good_path), "");
  const std::vector<RecordAt> records = TopLevelRecords(good);
  const RecordAt& chunk = First(records, '\x05');
  ASSERT_NE(chunk.header.find("compression=lz4"), std::string::npos);
  const std::string path = TempPath("check_lz4_bad.bag");
  std::string b = good;
  b[chunk.data_at] ^= 0x5a;  // the LZ4 frame's magic number
  ExpectError(path, b, fmt::format("record at byte {} does not decompress", chunk.at));
  // A chunk that says it expands 2000-fold: refused before its memory is asked for.
  b = good;
  const std::size_t size_at = chunk.header.find("size=") + 5;
  PutU32(&b, chunk.at + 4 + size_at, 2000 * chunk.data_len + (2u << 20));
  ExpectError(path, b, "expected at most 1 GiB and 1024x");
  std::filesystem::remove(path);
  std::filesystem::remove(good_path);
}

TEST(DatasetBagCheck, Bz2ChunksReadAsTheirUncompressedCopy) {
  const std::string plain_path = WrittenBag("check_plain.bag", false);
  const std::string bz2_path = TempPath("check_bz2.bag");
  {
    rosbag::Bag in(plain_path, rosbag::bagmode::Read);
    rosbag::Bag out(bz2_path, rosbag::bagmode::Write);
    out.setCompression(rosbag::compression::BZ2);
    for (const rosbag::MessageInstance& m : rosbag::View(in)) {
      out.write(m.getTopic(), m.getTime(), m, m.getConnectionHeader());
    }
  }
  ASSERT_NE(glio_test::Bytes(bz2_path).find("compression=bz2"), std::string::npos);
  const datasets::SensorLog plain = datasets::ReadSensorLog(plain_path, {});
  const datasets::SensorLog bz2 = datasets::ReadSensorLog(bz2_path, {});
  glio_test::ExpectSameMessages(plain.messages, bz2.messages);
  glio_test::ExpectSameTruthAndMetadata(plain, bz2);
  std::filesystem::remove(plain_path);
  std::filesystem::remove(bz2_path);
}

}  // namespace

namespace {

template <class M>
std::vector<std::uint8_t> Ros1Bytes(const M& msg) {
  std::vector<std::uint8_t> bytes(ros::serialization::serializationLength(msg));
  ros::serialization::OStream stream(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  ros::serialization::serialize(stream, msg);
  return bytes;
}

// DecodeRos1 reads what roscpp's serializer writes, field for field (a message re-serialized
// by roscpp gives the same bytes).
template <class M>
void ExpectDecodesAsRoscpp(const M& msg) {
  const std::vector<std::uint8_t> bytes = Ros1Bytes(msg);
  M back;
  datasets::internal::DecodeRos1(bytes.data(), bytes.size(), "test", &back);
  EXPECT_EQ(Ros1Bytes(back), bytes) << ros::message_traits::DataType<M>::value();
}

TEST(DatasetRos1Decode, ReadsWhatRoscppWritesAndRefusesCountsPastTheData) {
  std_msgs::Header header;
  header.seq = 7;
  header.stamp = ros::Time(12, 345678901);
  header.frame_id = "os_sensor";
  sensor_msgs::PointCloud2 cloud;
  cloud.header = header;
  cloud.height = 1;
  cloud.width = 2;
  sensor_msgs::PointField field;
  field.name = "x";
  field.offset = 0;
  field.datatype = sensor_msgs::PointField::FLOAT32;
  field.count = 1;
  cloud.fields = {field, field};
  cloud.fields[1].name = "y";
  cloud.point_step = 8;
  cloud.row_step = 16;
  cloud.data = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};
  cloud.is_dense = true;
  ExpectDecodesAsRoscpp(cloud);
  sensor_msgs::Imu imu;
  imu.header = header;
  imu.orientation.w = 1.0;
  imu.angular_velocity.z = 0.25;
  imu.linear_acceleration.z = 9.81;
  imu.linear_acceleration_covariance[4] = 1e-4;
  ExpectDecodesAsRoscpp(imu);
  sensor_msgs::NavSatFix fix;
  fix.header = header;
  fix.status.status = 2;
  fix.status.service = 1;
  fix.latitude = 45.5;
  fix.position_covariance[8] = 0.04;
  fix.position_covariance_type = 2;
  ExpectDecodesAsRoscpp(fix);
  nav_msgs::Odometry odom;
  odom.header = header;
  odom.child_frame_id = "base_link";
  odom.pose.pose.position.x = 3.0;
  odom.twist.covariance[35] = 0.5;
  ExpectDecodesAsRoscpp(odom);
  geometry_msgs::PoseStamped pose;
  pose.header = header;
  pose.pose.orientation.z = 0.5;
  ExpectDecodesAsRoscpp(pose);
  tf2_msgs::TFMessage tf;
  geometry_msgs::TransformStamped t;
  t.header = header;
  t.child_frame_id = "imu";
  t.transform.translation.y = -0.2;
  t.transform.rotation.w = 1.0;
  tf.transforms = {t, t};
  ExpectDecodesAsRoscpp(tf);
  std_msgs::String text;
  text.data = "lidar_model: vlp16";
  ExpectDecodesAsRoscpp(text);
  std_msgs::Float64MultiArray stamps;
  stamps.layout.dim.resize(1);
  stamps.layout.dim[0].label = "/points";
  stamps.layout.dim[0].size = 2;
  stamps.data = {1.5, 2.5};
  ExpectDecodesAsRoscpp(stamps);

  // A transform count of 4 billion in a 150-byte message (roscpp resized the vector first).
  std::vector<std::uint8_t> bytes = Ros1Bytes(tf);
  bytes[0] = bytes[1] = bytes[2] = bytes[3] = 0xff;
  tf2_msgs::TFMessage back;
  try {
    datasets::internal::DecodeRos1(bytes.data(), bytes.size(), "bag.bag: /tf_static", &back);
    ADD_FAILURE() << "a count past the data decoded";
  } catch (const glio::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bag.bag: /tf_static: ROS1 message data of"),
              std::string::npos)
        << e.what();
  }
  // A truncated cloud: the data's count says more bytes than are left.
  bytes = Ros1Bytes(cloud);
  bytes.resize(bytes.size() - 4);
  sensor_msgs::PointCloud2 short_cloud;
  EXPECT_THROW(datasets::internal::DecodeRos1(bytes.data(), bytes.size(), "x", &short_cloud),
               glio::InputError);
}

}  // namespace
