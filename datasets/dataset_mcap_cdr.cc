// CDR encoding and decoding of the ROS 2 messages of the MCAP datasets, and the decoding of the
// same messages in ROS1 serialization (bags): one Serialize per type, run by a writing or a
// reading archive, so that every direction and encoding shares the field order.
#include "datasets/dataset_mcap_cdr.h"

#include <fmt/format.h>
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include <cstring>

#include "datasets/dataset.h"

namespace datasets::internal {
namespace mcap {
namespace {

class CdrWriter {
 public:
  explicit CdrWriter(std::vector<std::uint8_t>* out) : out_(out) {
    out_->insert(out_->end(), {0x00, 0x01, 0x00, 0x00});  // CDR_LE, no options
    origin_ = out_->size();
  }
  template <class T>
  void Prim(const T& v) {
    Align(sizeof(T));
    Raw(&v, sizeof(T));
  }
  void Time(const ros::Time& t) {
    Prim(static_cast<std::int32_t>(t.sec));
    Prim(static_cast<std::uint32_t>(t.nsec));
  }
  void Str(const std::string& s) {
    Prim(static_cast<std::uint32_t>(s.size() + 1));
    Raw(s.data(), s.size());
    out_->push_back(0);
  }
  template <class T>
  void PrimSeq(const std::vector<T>& v) {
    Prim(static_cast<std::uint32_t>(v.size()));
    if (v.empty()) return;
    Align(sizeof(T));
    Raw(v.data(), v.size() * sizeof(T));
  }
  template <class Array>
  void PrimArray(const Array& a) {
    for (const auto& v : a) Prim(v);
  }
  void Seq(std::uint32_t) {}  // ROS 2's std_msgs/Header has no seq
  template <class T, class Fn>
  void StructSeq(const std::vector<T>& v, Fn&& each) {
    Prim(static_cast<std::uint32_t>(v.size()));
    for (const T& x : v) each(const_cast<T&>(x));
  }

 private:
  void Align(std::size_t n) {
    while ((out_->size() - origin_) % n != 0) out_->push_back(0);
  }
  void Raw(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    out_->insert(out_->end(), b, b + n);
  }
  std::vector<std::uint8_t>* out_;
  std::size_t origin_ = 0;
};

// Reads a message in CDR (kCdr: after the encapsulation header, each primitive aligned to its
// size, strings with their NUL) or in ROS1 serialization (the same fields in the same order,
// packed, strings without a NUL, std_msgs/Header with its seq and ros::Time as two uint32),
// every length checked against the bytes left before anything is sized by it: roscpp's own
// deserializer resizes a vector by its count before it reads the elements (a corrupt count of a
// ROS1 bag's /tf_static asked for 478 GB, found by tests/fuzz/fuzz_bag.cc).
class MessageReader {
 public:
  enum Encoding { kCdr, kRos1 };
  MessageReader(Encoding encoding,
                const std::uint8_t* data,
                std::size_t size,
                const std::string& where)
      : encoding_(encoding), data_(data), size_(size), where_(where) {
    if (encoding_ == kRos1) return;
    if (size < 4 || data[0] != 0x00 || data[1] != 0x01) {
      throw glio::InputError(fmt::format(
          "{}: CDR encapsulation {}: expected 00 01 (little-endian CDR, a ROS 2 message)", where,
          size < 2 ? std::string("missing") : fmt::format("{:02x} {:02x}", data[0], data[1])));
    }
    pos_ = origin_ = 4;
  }
  template <class T>
  void Prim(T& v) {
    Align(sizeof(T));
    std::memcpy(&v, Take(sizeof(T)), sizeof(T));
  }
  void Time(ros::Time& t) {
    std::int32_t sec = 0;  // ROS 2 builtin_interfaces/Time; ROS1's uint32 has the same bytes
    Prim(sec);
    Prim(t.nsec);
    t.sec = static_cast<std::uint32_t>(sec);
  }
  // std_msgs/Header's seq: ROS1 only.
  void Seq(std::uint32_t& seq) {
    if (encoding_ == kRos1) Prim(seq);
  }
  void Str(std::string& s) {
    std::uint32_t n = 0;
    Prim(n);
    const auto* p = reinterpret_cast<const char*>(Take(n));
    s.assign(p, encoding_ == kCdr && n > 0 && p[n - 1] == '\0' ? n - 1 : n);
  }
  template <class T>
  void PrimSeq(std::vector<T>& v) {
    std::uint32_t n = 0;
    Prim(n);
    if (n == 0) {
      v.clear();
      return;
    }
    Align(sizeof(T));
    if (n > (size_ - pos_) / sizeof(T)) Fail(std::uint64_t{n} * sizeof(T));
    v.resize(n);  // unaligned in ROS1 data: copied, not cast
    std::memcpy(v.data(), Take(n * sizeof(T)), n * sizeof(T));
  }
  template <class Array>
  void PrimArray(Array& a) {
    for (auto& v : a) Prim(v);
  }
  template <class T, class Fn>
  void StructSeq(std::vector<T>& v, Fn&& each) {
    std::uint32_t n = 0;
    Prim(n);
    if (n > size_ - pos_) Fail(n);  // every element takes at least one byte
    v.resize(n);
    for (T& x : v) each(x);
  }

 private:
  void Align(std::size_t n) {
    if (encoding_ == kRos1) return;
    const std::size_t rel = pos_ - origin_;
    const std::size_t pad = (n - rel % n) % n;
    if (pad > size_ - pos_) Fail(pad);
    pos_ += pad;
  }
  const std::uint8_t* Take(std::size_t n) {
    if (n > size_ - pos_) Fail(n);
    const std::uint8_t* p = data_ + pos_;
    pos_ += n;
    return p;
  }
  [[noreturn]] void Fail(std::uint64_t n) const {
    throw glio::InputError(
        fmt::format("{}: {} data of {} bytes ends at byte {}: expected {} more "
                    "bytes (truncated message or another type)",
                    where_, encoding_ == kCdr ? "CDR" : "ROS1 message", size_, pos_, n));
  }
  Encoding encoding_;
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  std::size_t origin_ = 0;
  const std::string& where_;
};

template <class A>
void Serialize(A& a, std_msgs::Header& h) {
  a.Seq(h.seq);
  a.Time(h.stamp);
  a.Str(h.frame_id);
}
// geometry_msgs::Vector3 and geometry_msgs::Point: float64 x, y, z.
template <class A, class Xyz>
void SerializeXyz(A& a, Xyz& v) {
  a.Prim(v.x);
  a.Prim(v.y);
  a.Prim(v.z);
}
template <class A>
void Serialize(A& a, geometry_msgs::Vector3& v) {
  SerializeXyz(a, v);
}
template <class A>
void Serialize(A& a, geometry_msgs::Point& v) {
  SerializeXyz(a, v);
}
template <class A>
void Serialize(A& a, geometry_msgs::Quaternion& q) {
  a.Prim(q.x);
  a.Prim(q.y);
  a.Prim(q.z);
  a.Prim(q.w);
}
template <class A>
void Serialize(A& a, geometry_msgs::Pose& p) {
  Serialize(a, p.position);
  Serialize(a, p.orientation);
}
template <class A>
void Serialize(A& a, sensor_msgs::PointCloud2& m) {
  Serialize(a, m.header);
  a.Prim(m.height);
  a.Prim(m.width);
  a.StructSeq(m.fields, [&](sensor_msgs::PointField& f) {
    a.Str(f.name);
    a.Prim(f.offset);
    a.Prim(f.datatype);
    a.Prim(f.count);
  });
  a.Prim(m.is_bigendian);
  a.Prim(m.point_step);
  a.Prim(m.row_step);
  a.PrimSeq(m.data);
  a.Prim(m.is_dense);
}
template <class A>
void Serialize(A& a, sensor_msgs::Imu& m) {
  Serialize(a, m.header);
  Serialize(a, m.orientation);
  a.PrimArray(m.orientation_covariance);
  Serialize(a, m.angular_velocity);
  a.PrimArray(m.angular_velocity_covariance);
  Serialize(a, m.linear_acceleration);
  a.PrimArray(m.linear_acceleration_covariance);
}
template <class A>
void Serialize(A& a, sensor_msgs::NavSatFix& m) {
  Serialize(a, m.header);
  a.Prim(m.status.status);
  a.Prim(m.status.service);
  a.Prim(m.latitude);
  a.Prim(m.longitude);
  a.Prim(m.altitude);
  a.PrimArray(m.position_covariance);
  a.Prim(m.position_covariance_type);
}
template <class A>
void Serialize(A& a, nav_msgs::Odometry& m) {
  Serialize(a, m.header);
  a.Str(m.child_frame_id);
  Serialize(a, m.pose.pose);
  a.PrimArray(m.pose.covariance);
  Serialize(a, m.twist.twist.linear);
  Serialize(a, m.twist.twist.angular);
  a.PrimArray(m.twist.covariance);
}
template <class A>
void Serialize(A& a, geometry_msgs::PoseStamped& m) {
  Serialize(a, m.header);
  Serialize(a, m.pose);
}
template <class A>
void Serialize(A& a, tf2_msgs::TFMessage& m) {
  a.StructSeq(m.transforms, [&](geometry_msgs::TransformStamped& t) {
    Serialize(a, t.header);
    a.Str(t.child_frame_id);
    Serialize(a, t.transform.translation);
    Serialize(a, t.transform.rotation);
  });
}
template <class A>
void Serialize(A& a, std_msgs::String& m) {
  a.Str(m.data);
}
template <class A>
void Serialize(A& a, std_msgs::Float64MultiArray& m) {
  a.StructSeq(m.layout.dim, [&](std_msgs::MultiArrayDimension& d) {
    a.Str(d.label);
    a.Prim(d.size);
    a.Prim(d.stride);
  });
  a.Prim(m.layout.data_offset);
  a.PrimSeq(m.data);
}

}  // namespace

template <class M>
void EncodeCdr(const M& msg, std::vector<std::uint8_t>* out) {
  CdrWriter writer(out);
  Serialize(writer, const_cast<M&>(msg));  // the writer only reads the fields
}

template <class M>
void DecodeCdr(const std::uint8_t* data, std::size_t size, const std::string& where, M* msg) {
  MessageReader reader(MessageReader::kCdr, data, size, where);
  Serialize(reader, *msg);
}

}  // namespace mcap

template <class M>
void DecodeRos1(const std::uint8_t* data, std::size_t size, const std::string& where, M* msg) {
  mcap::MessageReader reader(mcap::MessageReader::kRos1, data, size, where);
  mcap::Serialize(reader, *msg);
}

#define GLIO_MESSAGE_TYPE(T)                                                                  \
  template void mcap::EncodeCdr<T>(const T&, std::vector<std::uint8_t>*);                     \
  template void mcap::DecodeCdr<T>(const std::uint8_t*, std::size_t, const std::string&, T*); \
  template void DecodeRos1<T>(const std::uint8_t*, std::size_t, const std::string&, T*);
GLIO_MESSAGE_TYPE(sensor_msgs::PointCloud2)
GLIO_MESSAGE_TYPE(sensor_msgs::Imu)
GLIO_MESSAGE_TYPE(sensor_msgs::NavSatFix)
GLIO_MESSAGE_TYPE(nav_msgs::Odometry)
GLIO_MESSAGE_TYPE(geometry_msgs::PoseStamped)
GLIO_MESSAGE_TYPE(tf2_msgs::TFMessage)
GLIO_MESSAGE_TYPE(std_msgs::String)
GLIO_MESSAGE_TYPE(std_msgs::Float64MultiArray)
#undef GLIO_MESSAGE_TYPE

}  // namespace datasets::internal
