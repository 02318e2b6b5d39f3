// ROS 2 messages in CDR (the "cdr" message encoding of ROS 2 MCAP files) and their "ros2msg"
// schemas, for the message structs the readers and writers share (ROS1 structs: the fields of
// these messages are the same in ROS 2, except that std_msgs/Header has no seq and a stamp is
// builtin_interfaces/Time {int32 sec, uint32 nanosec}).
//
// CDR: a 4-byte encapsulation header (00 01 00 00: little-endian CDR), then the fields in order,
// each primitive aligned to its size counted from the end of the header; strings are a uint32
// length including the terminating NUL, the bytes and the NUL; sequences a uint32 element count
// and the elements; fixed-size arrays just the elements.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace datasets::internal::mcap {

// Appends the encapsulation header and the message. Defined for sensor_msgs::PointCloud2, Imu,
// NavSatFix, nav_msgs::Odometry, geometry_msgs::PoseStamped, tf2_msgs::TFMessage,
// std_msgs::String and std_msgs::Float64MultiArray.
template <class M>
void EncodeCdr(const M& msg, std::vector<std::uint8_t>* out);

// Decodes a message; throws glio::InputError "<where>: <what was expected>" for data that is not a
// little-endian CDR encoding of M.
template <class M>
void DecodeCdr(const std::uint8_t* data, std::size_t size, const std::string& where, M* msg);

// "sensor_msgs/PointCloud2" -> "sensor_msgs/msg/PointCloud2" and back ("pkg/msg/Type" and
// "pkg/Type" both give "pkg/Type").
std::string Ros2TypeName(const std::string& type);
std::string RosTypeName(const std::string& ros2_type);

// The ros2msg schema of a type named "pkg/Type": its definition, then each type it uses after a
// line of 80 '=' and "MSG: pkg/Type". Empty for a type not listed at EncodeCdr.
std::string Ros2MsgSchema(const std::string& type);

}  // namespace datasets::internal::mcap

namespace datasets::internal {

// Decodes a message in ROS1 serialization (a bag's message data: the fields of EncodeCdr's
// types packed little-endian, strings and sequences after a uint32 count, std_msgs/Header with
// its seq), every count checked against the bytes left; throws glio::InputError
// "<where>: <what was expected>".
template <class M>
void DecodeRos1(const std::uint8_t* data, std::size_t size, const std::string& where, M* msg);

}  // namespace datasets::internal
